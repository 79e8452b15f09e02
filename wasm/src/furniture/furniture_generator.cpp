// Furniture generator: boxes with known sizes (see furniture_generator.h). Each box is a closed mesh
// with its own vertices per face (as exporters write flat-shaded boxes), wound outward.
#include "chairfit/furniture/furniture_generator.h"

#include <cmath>

namespace chairfit {
namespace {

TriangleMesh box(const glm::vec3& lo, const glm::vec3& hi) {
  TriangleMesh m;
  // each face: 4 corners counter-clockwise seen from outside
  const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                          {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  const int faces[6][4] = {{4, 5, 6, 7}, {1, 0, 3, 2}, {5, 1, 2, 6}, {0, 4, 7, 3}, {7, 6, 2, 3}, {0, 1, 5, 4}};
  for (const auto& f : faces) {
    const uint32_t base = uint32_t(m.positions.size());
    for (int i : f) m.positions.push_back(c[i]);
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
  }
  return m;
}

class Builder {
 public:
  explicit Builder(GeneratedChair* out) : out_(out) {}
  void add(const std::string& name, const glm::vec3& lo, const glm::vec3& hi) {
    const TriangleMesh m = box(lo, hi);
    GeneratedComponent c;
    c.name = name;
    c.part = Part::Other;
    c.firstTriangle = uint32_t(out_->mesh.mesh.triangleCount());
    c.triangleCount = uint32_t(m.triangleCount());
    c.material = name.find("mattress") != std::string::npos ? "fabric" : "wood";
    out_->mesh.mesh.append(m);
    out_->mesh.triangleParts.insert(out_->mesh.triangleParts.end(), m.triangleCount(), Part::Other);
    out_->components.push_back(c);
  }

 private:
  GeneratedChair* out_;
};

// Built facing +Z, centred on x = z = 0: the desk's or table's top, legs, pedestal and panel.
void buildDesk(const FurnitureDesign& d, bool desk, Builder* b, FurnitureExpected* e) {
  const float hw = d.width_m / 2, hd = d.depth_m / 2, T = d.topHeight_m, under = T - d.topThickness_m, l = d.legSize_m;
  b->add("top", {-hw, under, -hd}, {hw, T, hd});
  const float xs[2] = {-hw, hw - l}, zs[2] = {-hd, hd - l};
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) {
      if (desk && d.pedestal && i == 1) continue;  // the pedestal stands at the right end
      b->add("leg_" + std::to_string(2 * i + k + 1), {xs[i], 0, zs[k]}, {xs[i] + l, under, zs[k] + l});
    }
  e->kneeClearanceHeight_m = under;
  e->kneeClearanceDepth_m = d.depth_m;
  if (desk && d.pedestal) {
    const float x0 = hw - d.pedestalWidth_m;
    b->add("pedestal", {x0, 0, -hd}, {hw, under, hd - 0.02f});
    for (int i = 0; i < 3; ++i) {
      const float y0 = under * i / 3 + 0.005f, y1 = under * (i + 1) / 3 - 0.005f;
      b->add("drawer_" + std::to_string(i + 1), {x0 + 0.01f, y0, hd - 0.02f}, {hw - 0.01f, y1, hd});
      b->add("drawer_handle_" + std::to_string(i + 1), {(x0 + hw) / 2 - 0.06f, y1 - 0.05f, hd}, {(x0 + hw) / 2 + 0.06f, y1 - 0.03f, hd + 0.03f});
    }
  }
  if (desk && d.modestyPanel) {
    const float z = hd - d.modestyPanelDepth_m;
    b->add("modesty_panel", {-hw + l, d.modestyPanelBottom_m, z - 0.02f}, {d.pedestal ? hw - d.pedestalWidth_m : hw - l, under, z});
    e->kneeClearanceDepth_m = d.modestyPanelDepth_m;
  }
}

void buildBed(const FurnitureDesign& d, Builder* b) {
  const float hw = d.bedWidth_m / 2, hl = d.length_m / 2, frameTop = d.mattressTop_m - d.mattressThickness_m;
  // head end at -Z (the front, the foot end, at +Z)
  b->add("bed_frame", {-hw - 0.03f, 0.1f, -hl}, {hw + 0.03f, frameTop, hl + 0.03f});
  for (int i = 0; i < 4; ++i) {
    const float x = i % 2 ? hw - 0.02f : -hw - 0.03f, z = i / 2 ? hl - 0.02f : -hl;
    b->add("bed_leg_" + std::to_string(i + 1), {x, 0, z}, {x + 0.05f, 0.1f, z + 0.05f});
  }
  b->add("mattress", {-hw, frameTop, -hl}, {hw, d.mattressTop_m, hl});
  b->add("headboard", {-hw - 0.03f, 0, -hl - 0.05f}, {hw + 0.03f, d.headboardHeight_m, -hl});
}

void buildCabinet(const FurnitureDesign& d, Builder* b, FurnitureExpected* e) {
  const float hw = d.cabinetWidth_m / 2, hd = d.cabinetDepth_m / 2, H = d.cabinetHeight_m, plinth = 0.08f, t = 0.02f;
  b->add("cabinet_body", {-hw, plinth, -hd}, {hw, H, hd - t});
  b->add("plinth", {-hw + 0.03f, 0, -hd + 0.03f}, {hw - 0.03f, plinth, hd - 0.05f});
  const float h = (H - plinth) / d.drawers;
  for (int i = 0; i < d.drawers; ++i) {
    const float y1 = H - i * h - 0.005f, y0 = H - (i + 1) * h + 0.005f;
    b->add("drawer_" + std::to_string(i + 1), {-hw + 0.005f, y0, hd - t}, {hw - 0.005f, y1, hd});
    const float hy = y1 - 0.06f;
    b->add("handle_" + std::to_string(i + 1), {-0.07f, hy - 0.01f, hd}, {0.07f, hy + 0.01f, hd + 0.03f});
    e->handleHeights_m.push_back(hy);
  }
}

// A bookcase: sides, back, bottom and top boards and `boards` boards between, open at the front (+Z).
void buildShelf(const FurnitureDesign& d, Builder* b, FurnitureExpected* e) {
  const float hw = d.cabinetWidth_m / 2, hd = d.cabinetDepth_m / 2, H = d.cabinetHeight_m, t = 0.02f, base = 0.06f;
  b->add("side_left", {-hw, 0, -hd}, {-hw + t, H, hd});
  b->add("side_right", {hw - t, 0, -hd}, {hw, H, hd});
  b->add("back", {-hw + t, 0, -hd}, {hw - t, H, -hd + t});
  b->add("top", {-hw + t, H - t, -hd + t}, {hw - t, H, hd});
  b->add("bottom", {-hw + t, 0, -hd + t}, {hw - t, base, hd});
  e->shelfHeights_m.push_back(base);
  for (int i = 1; i <= d.boards; ++i) {
    const float y = base + (H - t - base) * i / (d.boards + 1);
    b->add("board_" + std::to_string(i), {-hw + t, y - t, -hd + t}, {hw - t, y, hd - 0.01f});
    e->shelfHeights_m.push_back(y);
  }
}

// Turns the piece about Y so that +Z goes to `front`.
void turn(const glm::vec3& front, TriangleMesh* m) {
  const float a = std::atan2(front.x, front.z);
  const float c = std::cos(a), s = std::sin(a);
  for (auto& p : m->positions) p = glm::vec3(c * p.x + s * p.z, p.y, -s * p.x + c * p.z);
}

}  // namespace

Status generateFurniture(const FurnitureDesign& d, GeneratedChair* out, FurnitureExpected* e) {
  *out = GeneratedChair{};
  *e = FurnitureExpected{};
  const glm::vec3 f = d.front;
  const bool axis = std::abs(std::abs(f.x) + std::abs(f.z) - 1) < 1e-4f && (std::abs(f.x) < 1e-4f || std::abs(f.z) < 1e-4f) && f.y == 0;
  if (!axis) return Status::error(StatusCode::InvalidInput, "furniture design: the front must be +X, -X, +Z or -Z");
  Builder b(out);
  switch (d.kind) {
    case FurnitureDesignKind::Desk:
    case FurnitureDesignKind::Table: {
      if (!(d.topHeight_m >= 0.4f && d.topHeight_m <= 1.3f && d.width_m >= 0.4f && d.width_m <= 4 && d.depth_m >= 0.4f && d.depth_m <= 2.5f))
        return Status::error(StatusCode::InvalidInput, "furniture design: a desk or table top 0.4-1.3 m high, 0.4-4 m wide and 0.4-2.5 m deep");
      const bool desk = d.kind == FurnitureDesignKind::Desk;
      buildDesk(d, desk, &b, e);
      e->kind = desk ? "desk" : "table";
      e->topHeight_m = d.topHeight_m;
      e->topThickness_m = d.topThickness_m;
      break;
    }
    case FurnitureDesignKind::Bed:
      if (!(d.mattressTop_m >= 0.2f && d.mattressTop_m <= 1.0f && d.length_m >= 1.2f && d.length_m <= 2.6f && d.bedWidth_m >= 0.6f &&
            d.bedWidth_m <= 2.4f && d.mattressThickness_m > 0.03f && d.mattressThickness_m < d.mattressTop_m - 0.1f))
        return Status::error(StatusCode::InvalidInput, "furniture design: a bed 1.2-2.6 m long, 0.6-2.4 m wide, its mattress top 0.2-1 m high");
      buildBed(d, &b);
      e->kind = "bed";
      e->mattressTopHeight_m = d.mattressTop_m;
      e->length_m = d.length_m;
      e->width_m = d.bedWidth_m;
      break;
    case FurnitureDesignKind::Cabinet:
      if (!(d.cabinetHeight_m >= 0.4f && d.cabinetHeight_m <= 2.5f && d.cabinetDepth_m >= 0.25f && d.cabinetDepth_m <= 0.8f &&
            d.drawers >= 1 && d.drawers <= 8))
        return Status::error(StatusCode::InvalidInput, "furniture design: a cabinet 0.4-2.5 m high, 0.25-0.8 m deep, 1-8 drawers");
      buildCabinet(d, &b, e);
      e->kind = "cabinet";
      e->topHeight_m = d.cabinetHeight_m;
      break;
    case FurnitureDesignKind::Shelf:
      if (!(d.cabinetHeight_m >= 0.4f && d.cabinetHeight_m <= 2.5f && d.cabinetDepth_m >= 0.2f && d.cabinetDepth_m <= 0.8f &&
            d.boards >= 1 && d.boards <= 10))
        return Status::error(StatusCode::InvalidInput, "furniture design: a shelf 0.4-2.5 m high, 0.2-0.8 m deep, 1-10 boards");
      buildShelf(d, &b, e);
      e->kind = "shelf";
      e->topHeight_m = d.cabinetHeight_m;
      break;
  }
  turn(f, &out->mesh.mesh);
  e->forward = f;
  return Status::success();
}

}  // namespace chairfit
