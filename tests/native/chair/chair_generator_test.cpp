// Parametric chair generator (chair_generator.h): every kind and a set of variants must give a valid,
// closed, labelled mesh whose geometry has exactly the design parameters the header's conventions define.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "chairfit/chair/chair_generator.h"

using namespace chairfit;

namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

struct Variant {
  std::string name;
  ChairDesign design;
};

// Defaults of every kind plus designs that exercise the optional parts.
std::vector<Variant> variants() {
  std::vector<Variant> v;
  for (ChairKind k : allChairKinds()) v.push_back({std::string(chairKindName(k)) + "_default", defaultDesign(k)});
  auto add = [&](const std::string& name, ChairKind k, auto edit) {
    ChairDesign d = defaultDesign(k);
    edit(d);
    v.push_back({name, d});
  };
  add("office_no_arms_flat_back", ChairKind::Office, [](ChairDesign& d) {
    d.armrestHeight_m = 0;
    d.lumbarHeight_m = 0;
  });
  add("office_no_back", ChairKind::Office, [](ChairDesign& d) {
    d.backrestTop_m = 0;
    d.lumbarHeight_m = 0;
  });
  add("office_reclined_tilted", ChairKind::Office, [](ChairDesign& d) {
    d.seatAngle_deg = -4;
    d.seatToBackAngle_deg = 115;
    d.lumbarHeight_m = 0.24f;
  });
  add("dining_horizontal_slats", ChairKind::Dining, [](ChairDesign& d) {
    d.backStyle = BackStyle::HorizontalSlats;
    d.backSlats = 4;
  });
  add("dining_solid_arms", ChairKind::Dining, [](ChairDesign& d) {
    d.backStyle = BackStyle::Solid;
    d.armrestHeight_m = 0.2f;
  });
  add("dining_upholstered_lumbar", ChairKind::Dining, [](ChairDesign& d) {
    d.material = d.backMaterial = "fabric";
    d.cushionThickness_m = 0.05f;
    d.lumbarHeight_m = 0.18f;
  });
  add("dining_slatted_seat", ChairKind::Dining, [](ChairDesign& d) { d.seatSlats = 4; });
  add("bench_slatted_back_arms", ChairKind::Bench, [](ChairDesign& d) {
    d.seatSlats = 5;
    d.backrestTop_m = 0.4f;
    d.armrestHeight_m = 0.22f;
    d.seatCount = 2;
  });
  add("bench_single_back", ChairKind::Bench, [](ChairDesign& d) {
    d.seatCount = 1;
    d.backrestTop_m = 0.35f;
    d.backStyle = BackStyle::VerticalSlats;
  });
  add("stool_square_back", ChairKind::Stool, [](ChairDesign& d) {
    d.roundSeat = false;
    d.backrestTop_m = 0.3f;
    d.seatToBackAngle_deg = 100;
  });
  add("stool_round_cushion_back", ChairKind::Stool, [](ChairDesign& d) {
    d.material = d.backMaterial = "fabric";
    d.cushionThickness_m = 0.06f;
    d.backrestTop_m = 0.25f;
  });
  add("armchair_lumbar_one_arm", ChairKind::Armchair, [](ChairDesign& d) {
    d.lumbarHeight_m = 0.2f;
    d.armSides = 1;
  });
  add("sofa2_armless", ChairKind::Sofa2, [](ChairDesign& d) { d.armrestHeight_m = 0; });
  add("sofa3_no_back", ChairKind::Sofa3, [](ChairDesign& d) { d.backrestTop_m = 0; });
  add("chaise_no_arm", ChairKind::ChaiseLongue, [](ChairDesign& d) { d.armrestHeight_m = 0; });
  add("lounge_no_arms_lumbar", ChairKind::Lounge, [](ChairDesign& d) {
    d.armrestHeight_m = 0;
    d.lumbarHeight_m = 0.2f;
  });
  add("child_arms", ChairKind::Child, [](ChairDesign& d) {
    d.armrestHeight_m = 0.15f;
    d.backStyle = BackStyle::HorizontalSlats;
  });
  return v;
}

std::vector<glm::vec3> partVertices(const GeneratedChair& c, Part part) {
  std::vector<glm::vec3> out;
  const TriangleMesh& m = c.mesh.mesh;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    if (c.mesh.triangleParts[t] == part)
      for (int k = 0; k < 3; ++k) out.push_back(m.vertex(t, k));
  return out;
}

// Every undirected edge of a component is used by exactly two of its triangles, in opposite directions.
bool closedAndConsistent(const TriangleMesh& m, const GeneratedComponent& c, std::string* why) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (uint32_t t = c.firstTriangle; t < c.firstTriangle + c.triangleCount; ++t)
    for (int k = 0; k < 3; ++k) directed[{m.indices[t * 3 + k], m.indices[t * 3 + (k + 1) % 3]}]++;
  for (const auto& [e, n] : directed) {
    const auto rev = directed.find({e.second, e.first});
    if (n != 1 || rev == directed.end() || rev->second != 1) {
      *why = c.name + ": edge used " + std::to_string(n) + " times, reverse " +
             std::to_string(rev == directed.end() ? 0 : rev->second) + " times";
      return false;
    }
  }
  return true;
}

double signedVolume(const TriangleMesh& m, const GeneratedComponent& c) {
  double v = 0;
  for (uint32_t t = c.firstTriangle; t < c.firstTriangle + c.triangleCount; ++t)
    v += glm::dot(glm::dvec3(m.vertex(t, 0)), glm::cross(glm::dvec3(m.vertex(t, 1)), glm::dvec3(m.vertex(t, 2))));
  return v / 6;
}

// Points every 2 mm along the intersection of triangle t with the plane x = x0.
std::vector<glm::vec3> sliceAtX(const TriangleMesh& m, size_t t, float x0) {
  glm::vec3 ends[2];
  int n = 0;
  for (int k = 0; k < 3 && n < 2; ++k) {
    const glm::vec3 a = m.vertex(t, k), b = m.vertex(t, (k + 1) % 3);
    if ((a.x < x0) != (b.x < x0)) ends[n++] = a + (b - a) * ((x0 - a.x) / (b.x - a.x));
  }
  std::vector<glm::vec3> out;
  if (n < 2) return out;
  const int steps = 1 + int(glm::length(ends[1] - ends[0]) / 0.002f);
  for (int i = 0; i <= steps; ++i) out.push_back(ends[0] + (ends[1] - ends[0]) * (float(i) / float(steps)));
  return out;
}

// Least-squares line y = a + b z through points (z, y).
std::pair<double, double> fitLine(const std::vector<std::pair<float, float>>& pts) {
  double sz = 0, sy = 0, szz = 0, szy = 0;
  for (const auto& [z, y] : pts) {
    sz += z; sy += y; szz += double(z) * z; szy += double(z) * y;
  }
  const double n = double(pts.size());
  const double b = (n * szy - sz * sy) / (n * szz - sz * sz);
  return {(sy - b * sz) / n, b};
}

// Checks the conventions of chair_generator.h on the generated geometry.
void checkChair(const Variant& v) {
  SCOPED_TRACE(v.name);
  const ChairDesign& d = v.design;
  GeneratedChair c;
  const Status st = generateChair(d, &c);
  ASSERT_TRUE(st.ok()) << st.message;
  const TriangleMesh& m = c.mesh.mesh;
  const ExpectedParameters e = expectedParameters(d);

  // Mesh validity and labels.
  ASSERT_GT(m.triangleCount(), 500u);
  EXPECT_LT(m.triangleCount(), 30000u);
  ASSERT_EQ(c.mesh.triangleParts.size(), m.triangleCount());
  for (Part p : c.mesh.triangleParts) ASSERT_NE(p, Part::Unknown);
  for (const auto& p : m.positions) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t* i = &m.indices[t * 3];
    ASSERT_TRUE(i[0] != i[1] && i[1] != i[2] && i[0] != i[2]);
    ASSERT_GT(m.triangleArea(t), 1e-9f) << "triangle " << t;
  }
  uint32_t next = 0;
  for (const auto& comp : c.components) {
    ASSERT_EQ(comp.firstTriangle, next) << comp.name;
    ASSERT_GT(comp.triangleCount, 0u) << comp.name;
    next += comp.triangleCount;
    for (uint32_t t = comp.firstTriangle; t < next; ++t) ASSERT_EQ(c.mesh.triangleParts[t], comp.part) << comp.name;
    std::string why;
    EXPECT_TRUE(closedAndConsistent(m, comp, &why)) << why;
    EXPECT_GT(signedVolume(m, comp), 0.0) << comp.name << " is wound inside out";
    EXPECT_FALSE(comp.material.empty());
  }
  EXPECT_EQ(next, m.triangleCount());

  // Bounds: on the floor, centred laterally when symmetric.
  const Aabb box = boundsOf(m.positions);
  EXPECT_NEAR(box.min.y, 0.0f, 1e-4f);
  if (!(e.hasArms && d.armSides == 1)) EXPECT_NEAR(box.min.x + box.max.x, 0.0f, 1e-3f);
  EXPECT_LT(box.max.y, 1.6f);

  // Seat: top plane, front edge, rear edge and width of each seat, from the Seat vertices.
  const std::vector<glm::vec3> seat = partVertices(c, Part::Seat);
  ASSERT_FALSE(seat.empty());
  ASSERT_EQ(int(e.seatCentres.size()), d.seatCount);
  ASSERT_EQ(c.seatCentres.size(), e.seatCentres.size());
  for (int i = 0; i < d.seatCount; ++i) {
    SCOPED_TRACE("seat " + std::to_string(i));
    const glm::vec3 front = e.seatFrontPoints[i], srp = e.seatReferencePoints[i];
    EXPECT_LT(glm::length(c.seatCentres[i] - e.seatCentres[i]), 1e-6f);
    const float half = 0.5f * d.seatWidth_m;
    std::vector<glm::vec3> mine;
    for (const auto& p : seat)
      if (std::fabs(p.x - front.x) < half + 1e-4f) mine.push_back(p);
    float zMax = -1e9f, zMin = 1e9f, xMin = 1e9f, xMax = -1e9f;
    for (const auto& p : mine) {
      zMax = std::max(zMax, p.z); zMin = std::min(zMin, p.z); xMin = std::min(xMin, p.x); xMax = std::max(xMax, p.x);
    }
    EXPECT_NEAR(zMax, front.z, 1e-3f);
    EXPECT_NEAR(zMax - zMin, d.seatDepth_m, 2e-3f);
    EXPECT_NEAR(zMin, srp.z, 1e-3f);
    if (d.kind != ChairKind::Bench) EXPECT_NEAR(xMax - xMin, d.seatWidth_m, 2e-3f);  // benches: one wide board
    // Top plane: highest seat vertices per 1 cm of depth away from the rounded edges, fitted twice
    // (the second time without points below the first fit, e.g. slat edges beside a gap).
    std::map<int, float> top;
    auto inner = [&](const glm::vec3& p) {
      return std::fabs(p.x - front.x) <= half - 0.03f && p.z <= zMax - 0.03f && p.z >= zMin + 0.03f;
    };
    for (const auto& p : mine) {
      if (!inner(p)) continue;
      auto [it, fresh] = top.try_emplace(int(std::floor(p.z * 100)), p.y);
      if (!fresh) it->second = std::max(it->second, p.y);
    }
    std::vector<std::pair<float, float>> pts;
    for (const auto& p : mine)
      if (inner(p) && p.y >= top[int(std::floor(p.z * 100))] - 1e-6f) pts.push_back({p.z, p.y});
    ASSERT_GE(pts.size(), 3u);
    auto [a, b] = fitLine(pts);
    std::vector<std::pair<float, float>> kept;
    for (const auto& [z, y] : pts)
      if (y > a + b * z - 1e-3) kept.push_back({z, y});
    std::tie(a, b) = fitLine(kept);
    EXPECT_NEAR(std::atan(b) / kDeg, d.seatAngle_deg, 0.2f);
    EXPECT_NEAR(a + b * zMax, d.seatHeight_m, 2e-3f) << "seat top plane at the front edge";
    EXPECT_NEAR(a + b * srp.z, srp.y, 2e-3f) << "SRP on the seat top plane";
    EXPECT_NEAR(e.seatCentres[i].y, a + b * e.seatCentres[i].z, 2e-3f);
  }

  // Backrest: top, back line and lumbar point in the first seat's mid-sagittal band.
  const std::vector<glm::vec3> back = partVertices(c, Part::Back);
  EXPECT_EQ(e.hasBack, !back.empty());
  if (e.hasBack) {
    const glm::vec3 srp = e.seatReferencePoints[0];
    float topY = -1e9f;
    for (const auto& p : back) topY = std::max(topY, p.y);
    EXPECT_NEAR(topY - srp.y, d.backrestTop_m, 2e-3f) << "backrest top above the SRP";
    const float r = e.backRecline_deg * kDeg;
    EXPECT_NEAR(e.seatToBackAngle_deg, 90 + e.backRecline_deg - d.seatAngle_deg, 1e-4f);
    // Foremost point per 5 mm of height of the back's section by the plane x = srp.x.
    std::map<int, float> profile;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      if (c.mesh.triangleParts[t] != Part::Back) continue;
      for (const auto& q : sliceAtX(m, t, srp.x)) {
        auto [it, fresh] = profile.try_emplace(int(std::floor((q.y - srp.y) * 200)), q.z);
        if (!fresh) it->second = std::max(it->second, q.z);
      }
    }
    float bestBulge = 0, bestH = 0, lowest = 1e9f;
    int onLine = 0;
    for (const auto& [bin, z] : profile) {
      const float h = (bin + 0.5f) / 200.0f;
      const float bulge = (z - (srp.z - h * std::tan(r))) * std::cos(r);  // perpendicular to the line
      lowest = std::min(lowest, h);
      if (h < 0.03f || h > d.backrestTop_m - 0.04f) continue;
      if (bulge > bestBulge) { bestBulge = bulge; bestH = h; }
      const float L = d.lumbarHeight_m, halfBump = std::min({0.07f, L - 0.02f, d.backrestTop_m - 0.04f - L});
      const bool inBump = e.hasLumbar && std::fabs(h - L) < halfBump + 0.015f;
      if (inBump) continue;
      EXPECT_LT(bulge, 0.002f) << "front face ahead of the back line at h = " << h;
      if (bulge > -0.002f) ++onLine;  // elsewhere the section is behind the line only at rounded edges
    }
    EXPECT_GE(onLine, 5) << "too little of the front face lies on the back line";
    EXPECT_LT(lowest, 0.11f) << "the back starts within 11 cm above the SRP";
    if (e.hasLumbar) {
      EXPECT_NEAR(bestBulge, d.lumbarDepth_m, 3e-3f);
      EXPECT_NEAR(bestH, d.lumbarHeight_m, 0.012f);
    } else {
      EXPECT_LT(bestBulge, 0.004f);
    }
  }

  // Armrests: flat tops at the design height, inner faces at the clear width, 5-10 cm of flat top.
  const std::vector<glm::vec3> arm = partVertices(c, Part::Arm);
  EXPECT_EQ(e.hasArms, !arm.empty());
  if (e.hasArms) {
    const float srpY = e.seatReferencePoints[0].y;
    const bool sofa = d.kind == ChairKind::Sofa2 || d.kind == ChairKind::Sofa3;
    const float clear = 0.5f * (e.seatCount * d.seatWidth_m + (e.seatCount - 1) * (sofa ? d.cushionGap_m : 0));
    for (float side : {1.0f, -1.0f}) {
      if (side < 0 && d.armSides == 1) continue;
      float topY = -1e9f, inner = 1e9f;
      for (const auto& p : arm)
        if (p.x * side > 0) { topY = std::max(topY, p.y); inner = std::min(inner, p.x * side); }
      EXPECT_NEAR(topY - srpY, d.armrestHeight_m, 1e-3f);
      EXPECT_NEAR(inner, clear, 1e-3f);
      float x0 = 1e9f, x1 = -1e9f, z0 = 1e9f, z1 = -1e9f;
      for (const auto& p : arm)
        if (p.x * side > 0 && p.y > topY - 5e-4f) {
          x0 = std::min(x0, p.x); x1 = std::max(x1, p.x); z0 = std::min(z0, p.z); z1 = std::max(z1, p.z);
        }
      EXPECT_GE(x1 - x0, 0.045f);
      EXPECT_LE(x1 - x0, 0.105f);
      EXPECT_GE(z1 - z0, 0.6f * d.seatDepth_m) << "armrest spans most of the seat depth";
    }
    if (d.armSides == 2) EXPECT_NEAR(e.armClearWidth_m, 2 * clear, 1e-4f);
  }
}

}  // namespace

TEST(ChairGenerator, KindNamesRoundTrip) {
  ASSERT_EQ(allChairKinds().size(), 10u);
  for (ChairKind k : allChairKinds()) {
    ChairKind back;
    ASSERT_TRUE(parseChairKind(chairKindName(k), &back));
    EXPECT_EQ(back, k);
  }
  ChairKind k;
  EXPECT_TRUE(parseChairKind("Sofa3", &k));
  EXPECT_EQ(k, ChairKind::Sofa3);
  EXPECT_STREQ(chairKindName(ChairKind::ChaiseLongue), "chaise");
  EXPECT_FALSE(parseChairKind("throne", &k));
}

TEST(ChairGenerator, DefaultsAreRealistic) {
  const ChairDesign office = defaultDesign(ChairKind::Office);
  EXPECT_FLOAT_EQ(office.seatHeight_m, 0.46f);
  EXPECT_FLOAT_EQ(office.seatWidth_m, 0.48f);
  EXPECT_FLOAT_EQ(office.seatDepth_m, 0.45f);
  EXPECT_GT(office.lumbarHeight_m, 0);
  EXPECT_GT(office.armrestHeight_m, 0);
  const ChairDesign lounge = defaultDesign(ChairKind::Lounge);
  EXPECT_FLOAT_EQ(lounge.seatHeight_m, 0.38f);
  EXPECT_FLOAT_EQ(lounge.seatDepth_m, 0.55f);
  EXPECT_GE(lounge.seatToBackAngle_deg, 110);
  EXPECT_LE(lounge.seatToBackAngle_deg, 115);
  EXPECT_FLOAT_EQ(defaultDesign(ChairKind::Stool).seatHeight_m, 0.65f);
  EXPECT_LE(defaultDesign(ChairKind::Stool).backrestTop_m, 0);
  EXPECT_EQ(defaultDesign(ChairKind::Sofa2).seatCount, 2);
  EXPECT_EQ(defaultDesign(ChairKind::Sofa3).seatCount, 3);
  EXPECT_FLOAT_EQ(defaultDesign(ChairKind::Sofa3).seatWidth_m, 0.6f);
  EXPECT_FLOAT_EQ(defaultDesign(ChairKind::Sofa3).seatHeight_m, 0.43f);
  EXPECT_LT(defaultDesign(ChairKind::Child).seatHeight_m, 0.35f);
  for (ChairKind k : allChairKinds()) EXPECT_TRUE(validateChairDesign(defaultDesign(k)).ok()) << chairKindName(k);
}

TEST(ChairGenerator, EveryVariantMatchesItsDesign) {
  for (const auto& v : variants()) checkChair(v);
}

TEST(ChairGenerator, SofaCushionsAreSeparatedByACrease) {
  const ChairDesign d = defaultDesign(ChairKind::Sofa3);
  GeneratedChair c;
  ASSERT_TRUE(generateChair(d, &c).ok());
  std::vector<std::pair<float, float>> spans;  // lateral extent of each seat cushion
  for (const auto& comp : c.components) {
    if (comp.part != Part::Seat) continue;
    float x0 = 1e9f, x1 = -1e9f;
    for (uint32_t t = comp.firstTriangle; t < comp.firstTriangle + comp.triangleCount; ++t)
      for (int k = 0; k < 3; ++k) {
        x0 = std::min(x0, c.mesh.mesh.vertex(t, k).x);
        x1 = std::max(x1, c.mesh.mesh.vertex(t, k).x);
      }
    spans.push_back({x0, x1});
  }
  ASSERT_EQ(spans.size(), 3u);
  std::sort(spans.begin(), spans.end());
  for (size_t i = 0; i < spans.size(); ++i) {
    EXPECT_NEAR(spans[i].second - spans[i].first, d.seatWidth_m, 1e-3f);
    if (i > 0) {
      const float gap = spans[i].first - spans[i - 1].second;
      EXPECT_NEAR(gap, d.cushionGap_m, 1e-3f);
      EXPECT_GE(gap, 0.01f);
      EXPECT_LE(gap, 0.02f);
    }
  }
}

TEST(ChairGenerator, PlainBenchIsOneBoard) {
  const ChairDesign d = defaultDesign(ChairKind::Bench);
  GeneratedChair c;
  ASSERT_TRUE(generateChair(d, &c).ok());
  int boards = 0;
  for (const auto& comp : c.components)
    if (comp.part == Part::Seat) ++boards;
  EXPECT_EQ(boards, 1);
  float x0 = 1e9f, x1 = -1e9f;
  for (const auto& p : partVertices(c, Part::Seat)) { x0 = std::min(x0, p.x); x1 = std::max(x1, p.x); }
  EXPECT_NEAR(x1 - x0, d.seatCount * d.seatWidth_m, 1e-3f);
  EXPECT_EQ(c.seatCentres.size(), size_t(d.seatCount));
}

TEST(ChairGenerator, DetailScalesTheTriangleCount) {
  ChairDesign d = defaultDesign(ChairKind::Office);
  GeneratedChair base, fine;
  ASSERT_TRUE(generateChair(d, &base).ok());
  d.detail = 2.5f;
  ASSERT_TRUE(generateChair(d, &fine).ok());
  EXPECT_GT(base.mesh.mesh.triangleCount(), 2000u);
  EXPECT_LT(base.mesh.mesh.triangleCount(), 20000u);
  EXPECT_GT(fine.mesh.mesh.triangleCount(), 40000u) << "detail 2.5 makes a benchmark-size chair";
}

TEST(ChairGenerator, RejectsBadDesigns) {
  auto code = [](auto edit, ChairKind k = ChairKind::Dining) {
    ChairDesign d = defaultDesign(k);
    edit(d);
    GeneratedChair c;
    const Status st = generateChair(d, &c);
    EXPECT_FALSE(st.message.empty() && !st.ok());
    return st.code;
  };
  EXPECT_EQ(code([](ChairDesign& d) { d.seatHeight_m = std::numeric_limits<float>::quiet_NaN(); }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.seatWidth_m = -0.4f; }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.seatDepth_m = std::numeric_limits<float>::infinity(); }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.seatCount = 3; }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.seatCount = 2; }, ChairKind::Sofa3), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.backrestTop_m = 0; d.lumbarHeight_m = 0.2f; }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.lumbarHeight_m = 0.5f; }, ChairKind::Office), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.seatToBackAngle_deg = 80; }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.seatHeight_m = 0.3f; }, ChairKind::Office), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.roundSeat = true; }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.backStyle = BackStyle::VerticalSlats; }, ChairKind::Sofa2), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.material = ""; }), StatusCode::InvalidInput);
  EXPECT_EQ(code([](ChairDesign& d) { d.detail = 0; }), StatusCode::InvalidInput);
  ChairDesign d = defaultDesign(ChairKind::Dining);
  d.seatHeight_m = std::numeric_limits<float>::quiet_NaN();
  const Status st = validateChairDesign(d);
  EXPECT_NE(st.message.find("seatHeight_m"), std::string::npos) << st.message;
}

TEST(ChairGenerator, JsonRoundTrip) {
  for (ChairKind k : allChairKinds()) {
    ChairDesign d = defaultDesign(k);
    d.detail = 1.5f;
    const nlohmann::json j = chairDesignToJson(d);
    EXPECT_EQ(j["kind"], chairKindName(k));
    ChairDesign back;
    const Status st = chairDesignFromJson(nlohmann::json::parse(j.dump()), &back);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(chairDesignToJson(back), j);
    EXPECT_EQ(back.kind, d.kind);
    EXPECT_FLOAT_EQ(back.seatHeight_m, d.seatHeight_m);
    EXPECT_EQ(back.material, d.material);
    EXPECT_EQ(back.backStyle, d.backStyle);
  }
}

TEST(ChairGenerator, JsonMissingKeysTakeTheKindDefaults) {
  ChairDesign d;
  ASSERT_TRUE(chairDesignFromJson(nlohmann::json{{"kind", "office"}, {"seatHeight_m", 0.5}}, &d).ok());
  EXPECT_EQ(d.kind, ChairKind::Office);
  EXPECT_FLOAT_EQ(d.seatHeight_m, 0.5f);
  EXPECT_FLOAT_EQ(d.seatWidth_m, defaultDesign(ChairKind::Office).seatWidth_m);
}

TEST(ChairGenerator, JsonRejectsBadInput) {
  auto fails = [](const nlohmann::json& j, const std::string& mentions) {
    ChairDesign d;
    const Status st = chairDesignFromJson(j, &d);
    EXPECT_EQ(st.code, StatusCode::InvalidInput) << j.dump();
    EXPECT_NE(st.message.find(mentions), std::string::npos) << st.message;
  };
  fails(nlohmann::json::array(), "object");
  fails({{"seatHeight_m", 0.4}}, "kind");
  fails({{"kind", "throne"}}, "throne");
  fails({{"kind", "dining"}, {"seatHieght_m", 0.4}}, "seatHieght_m");
  fails({{"kind", "dining"}, {"seatHeight_m", "tall"}}, "seatHeight_m");
  fails({{"kind", "dining"}, {"seatHeight_m", std::numeric_limits<double>::quiet_NaN()}}, "seatHeight_m");
  fails({{"kind", "dining"}, {"seatWidth_m", -0.4}}, "seatWidth_m");
  fails({{"kind", "dining"}, {"seatCount", 1.5}}, "seatCount");
  fails({{"kind", "dining"}, {"backStyle", "wicker"}}, "backStyle");
  fails({{"kind", "dining"}, {"roundSeat", 1}}, "roundSeat");
}
