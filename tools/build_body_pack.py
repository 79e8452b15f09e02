#!/usr/bin/env python3
"""Builds the body data pack public/data/body-pack.bin from the CC0 MakeHuman data in the anny wheel.

    python3 tools/build_body_pack.py [--wheel .cache/anny-0.6.2-py3-none-any.whl] [--out public/data/body-pack.bin]

Standard library only (zipfile, gzip, json, struct, hashlib, zlib). Reads anny/data/mpfb2/** (CC0-1.0,
MakeHuman / MPFB2) straight out of the wheel; nothing else in the wheel is used. See NOTICE. The C++ reader is wasm/src/body/body_pack.cpp (keep both in step; bump FORMAT_VERSION
on any incompatible change).

What goes in (all in metres, Y up, the body facing +Z, the person's left at +X):
  - the base mesh's `body` group only (13,380 vertices; its 13,378 quads split along the shorter diagonal
    into triangles); the helper geometry (eyes, teeth, tongue, tights, skirt, hair, genital proxy) is dropped.
    The group is a closed 2-manifold (no boundary edges: eye sockets and mouth are closed), so its volume is
    well defined.
  - the vertices of the `joint-*` cubes the rig needs (after the mesh vertices, "rig vertices").
  - targets as symmetric half-mesh deltas: the base mesh and all targets used but two are exactly
    left/right symmetric (hm08.mirror; the two are symmetrised, see quantise), so only right and midline
    vertices are stored and the left side is mirrored.
    Deltas are int16 in QUANT_STEP_M steps (0.05 mm), stored as a bitmask + packed deltas or as
    (index, delta) lists, whichever is smaller. Identical targets are stored once.
  - macro targets for sex x age x muscle x weight x height with race fixed at 1/3 each (the three race
    targets averaged into one per sex and age) and proportions fixed at 0.5 (0.5 x ideal + 0.5 x uncommon
    pre-added per combination), adult ages only (the `young` and `old` anchors: 16 years and up).
  - local targets for calibration and overrides as bidirectional modifiers (decr / incr), see MODIFIERS.
  - the game_engine rig's head / tail vertex lists (CUBE strategy: the cube's 8 vertices, averaged) for
    the bones that map to the 18 joints, and which bone end each joint is (JOINT_SOURCES).
  - game_engine skin weights folded onto the 18 joints (bone_to_joint), top 4, renormalised.
  - a body-part label per mesh vertex (avatar.h BodyPart), from the dominant folded weight plus
    geometric rules (label_parts).

Pack layout (little-endian; the reader checks every count and index):
  header, 64 bytes:
    0  char[8]  magic "CFBODYPK"
    8  u32      format version (FORMAT_VERSION)
    12 u32      header size (64)
    16 u8[32]   sha256 of the wheel the data came from
    48 u32      crc32 (zlib) of bytes [64, file size)
    52 u32      file size
    56 u32      section count
    60 u32      reserved (0)
  section table: count x (char[4] tag, u32 offset, u32 size); sections start on 4-byte boundaries.
  'INFO' UTF-8 JSON: provenance, licence, counts (informative only).
  'VERT' u32 meshVertexCount, u32 rigVertexCount, u32 halfCount, f32 quantStep_m,
         u16 halfRef[meshVertexCount + rigVertexCount] (low 15 bits: half-vertex index; bit 15: mirrored,
         i.e. negate x), pad to 4, f32 base[halfCount][3].
  'TRIS' u32 triangleCount, u16 indices[triangleCount][3] (counter-clockwise seen from outside).
  'TGTS' u32 targetCount, then per target: u16 nameLength, name, u8 encoding, u32 entryCount and
         encoding 0 (bitmask): u8 mask[ceil(halfCount / 8)] (bit i of byte i/8, LSB first), i16 delta[entryCount][3]
         encoding 1 (list):    (u16 halfIndex, i16 delta[3]) x entryCount, indices increasing.
  'MACR' u8 n + f32 anchors[n] for gender (0 male, 1 female), age, muscle, weight; u32 entryCount;
         entries of 8 bytes: u8 kind, u8 gender, u8 age, u8 muscle, u8 weight, u8 variant, u16 target.
         kind 0 race mix (gender, age), 1 universal, 2 height (variant 0 minheight, 1 maxheight),
         3 proportions mix. A combination's weight is the product of its components' coefficients.
  'MODS' u32 count, per modifier: u16 nameLength, name, i32 decrTarget, i32 incrTarget (-1: none).
  'RIG ' u32 boneCount, per bone: u16 nameLength, name, u16 n, u16 headVertices[n], u16 m, u16 tailVertices[m]
         (pack vertex indices; the end's position is their mean); then 18 x (u8 bone, u8 end: 0 head 1 tail).
  'SKIN' u8 joints[meshVertexCount][4], u16 weights[meshVertexCount][4] (each row sums to 65535).
  'PART' u8 part[meshVertexCount] (BodyPart).
Size: about 2.7 MB (2.3 MB of it the 98 distinct targets); about 6 s.
"""
import argparse
import gzip
import hashlib
import json
import os
import struct
import time
import zipfile
import zlib

FORMAT_VERSION = 1
MAGIC = b"CFBODYPK"
WHEEL_NAME = "anny-0.6.2-py3-none-any.whl"
WHEEL_SHA256 = "bad70bdc2be0dfa9880d60129c3a1339678f08f493184f637dc2825c3e27b8d2"
DATA = "anny/data/mpfb2/"
DM = 0.1                      # the OBJ and targets are in decimetres
QUANT_STEP_M = 0.00005        # 0.05 mm per int16 step: +-1.64 m range

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

# Macro anchors (BODY-MODEL.md, the anny convention): gender male 0 / female 1; age young 2/3, old 1
# (baby 0 and child 1/3 are left out: the pack covers adults); muscle and weight min 0, average 1/2, max 1.
GENDERS = [("male", 0.0), ("female", 1.0)]
AGES = [("young", 2.0 / 3.0), ("old", 1.0)]
MUSCLES = [("minmuscle", 0.0), ("averagemuscle", 0.5), ("maxmuscle", 1.0)]
WEIGHTS = [("minweight", 0.0), ("averageweight", 0.5), ("maxweight", 1.0)]
RACES = ["african", "asian", "caucasian"]
KIND_RACE, KIND_UNIVERSAL, KIND_HEIGHT, KIND_PROPORTIONS = 0, 1, 2, 3

# Local targets kept as modifiers: name -> (decr target, incr target), paths under targets/ without
# ".target.gz". Their measured effects are listed in body_model.h (BodyModifier).
MODIFIERS = [
    ("legs/lowerlegs-height", "legs/lowerlegs-height-decr", "legs/lowerlegs-height-incr"),
    ("legs/upperlegs-height", "legs/upperlegs-height-decr", "legs/upperlegs-height-incr"),
    ("hip/hip-scale-horiz", "hip/hip-scale-horiz-decr", "hip/hip-scale-horiz-incr"),
    ("hip/hip-scale-depth", "hip/hip-scale-depth-decr", "hip/hip-scale-depth-incr"),
    ("hip/hip-trans-vert", "hip/hip-trans-down", "hip/hip-trans-up"),
    ("buttocks/buttocks-volume", "buttocks/buttocks-volume-decr", "buttocks/buttocks-volume-incr"),
    ("legs/measure-thigh-circ", "legs/measure-thigh-circ-decr", "legs/measure-thigh-circ-incr"),
    ("torso/torso-scale-vert", "torso/torso-scale-vert-decr", "torso/torso-scale-vert-incr"),
    ("torso/torso-scale-depth", "torso/torso-scale-depth-decr", "torso/torso-scale-depth-incr"),
    ("torso/measure-shoulder-dist", "torso/measure-shoulder-dist-decr", "torso/measure-shoulder-dist-incr"),
    ("neck/measure-neck-height", "neck/measure-neck-height-decr", "neck/measure-neck-height-incr"),
    ("arms/measure-upperarm-length", "arms/measure-upperarm-length-decr", "arms/measure-upperarm-length-incr"),
    ("arms/measure-lowerarm-length", "arms/measure-lowerarm-length-decr", "arms/measure-lowerarm-length-incr"),
]

# Joint enum order of skeleton.h.
JOINTS = ["pelvis", "chest", "neck", "head", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow",
          "r_wrist", "l_hip", "l_knee", "l_ankle", "l_toe", "r_hip", "r_knee", "r_ankle", "r_toe"]
J = {n: i for i, n in enumerate(JOINTS)}

# Where each joint lies: the head (0) or tail (1) of a game_engine bone.
#   pelvis   pelvis head (joint-pelvis cube: mid-pelvis, 2-3 cm above the hip joints)
#   chest    spine_03 head (joint-spine-2: thoraco-lumbar junction, ~T12/L1): the lumbar spine
#            (spine_01, spine_02) moves with the pelvis, the thorax with the chest
#   neck     neck_01 head (joint-neck: ~C7/T1, the base of the neck)
#   head     head head (joint-head: the skull base, ~C1); the head above it moves with the neck bone
#   shoulder / elbow / wrist: upperarm / lowerarm / hand heads (glenohumeral, elbow, wrist centres)
#   hip / knee / ankle: thigh / calf / foot heads; toe: ball head (joint-*-foot-1: the ball of the foot,
#            the metatarsophalangeal joints), the toes beyond it move with the toe joint.
JOINT_SOURCES = {
    "pelvis": ("pelvis", 0), "chest": ("spine_03", 0), "neck": ("neck_01", 0), "head": ("head", 0),
    "l_shoulder": ("upperarm_l", 0), "l_elbow": ("lowerarm_l", 0), "l_wrist": ("hand_l", 0),
    "r_shoulder": ("upperarm_r", 0), "r_elbow": ("lowerarm_r", 0), "r_wrist": ("hand_r", 0),
    "l_hip": ("thigh_l", 0), "l_knee": ("calf_l", 0), "l_ankle": ("foot_l", 0), "l_toe": ("ball_l", 0),
    "r_hip": ("thigh_r", 0), "r_knee": ("calf_r", 0), "r_ankle": ("foot_r", 0), "r_toe": ("ball_r", 0),
}
RIG_BONES = ["pelvis", "spine_01", "spine_02", "spine_03", "neck_01", "head",
             "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l", "thigh_l", "calf_l", "foot_l", "ball_l",
             "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r", "thigh_r", "calf_r", "foot_r", "ball_r"]


def bone_to_joint(bone):
    """game_engine bone -> joint: each source bone's weight goes to the joint whose bone it moves with.
    The clavicles go to the chest: a seated body barely lifts its shoulders, and folding them into the
    shoulder joint would swing the trapezius with the arm."""
    if bone in ("Root", "pelvis", "spine_01", "spine_02"):
        return J["pelvis"]
    if bone in ("spine_03", "clavicle_l", "clavicle_r"):
        return J["chest"]
    if bone == "neck_01":
        return J["neck"]
    if bone == "head":
        return J["head"]
    side = bone[-1]
    if bone[-2:] not in ("_l", "_r"):
        raise SystemExit(f"build_body_pack: unexpected game_engine bone {bone}")
    base = bone[:-2]
    table = {"upperarm": "shoulder", "lowerarm": "elbow", "hand": "wrist", "thigh": "hip", "calf": "knee",
             "foot": "ankle", "ball": "toe"}
    if base in table:
        return J[f"{side}_{table[base]}"]
    if base.split("_")[0] in ("thumb", "index", "middle", "ring", "pinky"):
        return J[f"{side}_wrist"]
    raise SystemExit(f"build_body_pack: no joint for game_engine bone {bone}")


# BodyPart enum order of avatar.h.
PARTS = ["head", "neck", "chest", "back", "waist", "buttocks", "thighs", "legs", "feet", "upperArms",
         "forearms", "hands"]
P = {n: i for i, n in enumerate(PARTS)}


def fail(msg):
    raise SystemExit(f"build_body_pack: {msg}")


class Wheel:
    def __init__(self, path):
        self.zip = zipfile.ZipFile(path)
        self.names = set(self.zip.namelist())

    def read(self, rel):
        name = DATA + rel
        if name not in self.names:
            fail(f"{name} is not in the wheel")
        return self.zip.read(name)

    def target(self, rel):
        """A target as (vertex indices, dx, dy, dz) lists, decimetres, 0-based indices of the 19,158-vertex OBJ."""
        text = gzip.decompress(self.read(f"targets/{rel}.target.gz")).decode("ascii")
        if "#" in text:
            text = "\n".join(line for line in text.split("\n") if not line.startswith("#"))
        tok = text.split()
        if len(tok) % 4:
            fail(f"target {rel} is malformed")
        return (list(map(int, tok[0::4])), list(map(float, tok[1::4])), list(map(float, tok[2::4])),
                list(map(float, tok[3::4])))


def parse_obj(text):
    verts, faces, cur = [], {}, None
    for line in text.split("\n"):
        if line.startswith("v "):
            t = line.split()
            verts.append((float(t[1]), float(t[2]), float(t[3])))
        elif line.startswith("g "):
            cur = line.split()[1]
            faces.setdefault(cur, [])
        elif line.startswith("f "):
            faces[cur].append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    return verts, faces


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def mean(points):
    n = len(points)
    return tuple(sum(p[k] for p in points) / n for k in range(3))


class Builder:
    def __init__(self, wheel):
        self.w = wheel
        t = time.time()
        self.V, self.F = parse_obj(wheel.read("3dobjs/base.obj").decode("utf-8"))
        self.mirror, self.side = {}, {}
        for line in wheel.read("mesh_metadata/hm08.mirror").decode("ascii").split("\n"):
            t3 = line.split()
            if len(t3) == 3:
                self.mirror[int(t3[0])] = int(t3[1])
                self.side[int(t3[0])] = t3[2]
        self.rig = json.loads(wheel.read("rigs/standard/rig.game_engine.json"))
        self.cubes = {k: sorted({i for f in v for i in f}) for k, v in self.F.items() if k.startswith("joint-")}
        self.t_load = time.time() - t

    # --- vertex spaces -------------------------------------------------------------------------------
    def build_vertices(self):
        body = self.F.get("body")
        if not body:
            fail("base.obj has no 'body' group")
        used = sorted({i for f in body for i in f})
        self.mesh_src = used                                 # pack mesh vertex -> OBJ vertex
        # Rig vertices: every vertex a needed bone end refers to, plus their mirrors.
        self.bone_ends = {}
        rig_src = set()
        for b in RIG_BONES:
            if b not in self.rig:
                fail(f"rig.game_engine.json has no bone {b}")
            ends = []
            for e in ("head", "tail"):
                s = self.rig[b][e]
                if s["strategy"] == "CUBE":
                    vs = self.cubes.get(s["cube_name"])
                    if not vs:
                        fail(f"no cube {s['cube_name']} for {b}.{e}")
                elif s["strategy"] == "VERTEX":
                    vs = [s["vertex_index"]]
                elif s["strategy"] == "MEAN":
                    vs = list(s["vertex_indices"])
                else:
                    fail(f"unknown strategy {s['strategy']} for {b}.{e}")
                ends.append(vs)
                rig_src.update(vs)
            self.bone_ends[b] = ends
        used_set = set(used)
        rig_src = {v for v in rig_src if v not in used_set}
        rig_src |= {self.mirror[v] for v in rig_src if self.mirror[v] not in used_set}
        self.rig_src = sorted(rig_src)
        self.pack_src = self.mesh_src + self.rig_src        # pack vertex -> OBJ vertex
        self.pack_of = {v: i for i, v in enumerate(self.pack_src)}
        if len(self.pack_src) >= 32768:
            fail("too many vertices for 15-bit half indices")
        # Half space: right and midline vertices; left ones mirror their partner.
        self.half_src = [v for v in self.pack_src if self.side[v] != "l"]
        self.half_of = {v: i for i, v in enumerate(self.half_src)}
        self.half_ref = []
        for v in self.pack_src:
            if self.side[v] == "l":
                m = self.mirror[v]
                if m not in self.half_of or self.side[m] != "r":
                    fail(f"vertex {v} has no mirrored partner in the pack")
                self.half_ref.append(self.half_of[m] | 0x8000)
            else:
                self.half_ref.append(self.half_of[v])
        # Per half vertex: flat-array offsets of its own pack vertex and of its mirror (itself on the midline).
        own = [3 * self.pack_of[v] for v in self.half_src]
        mir = [3 * self.pack_of[self.mirror[v]] for v in self.half_src]
        self.sym_index = (own, [i + 1 for i in own], [i + 2 for i in own], mir, [i + 1 for i in mir], [i + 2 for i in mir])
        for v in self.pack_src:                              # the base mesh must be exactly symmetric
            a, b = self.V[v], self.V[self.mirror[v]]
            if abs(a[0] + b[0]) > 1e-6 or abs(a[1] - b[1]) > 1e-6 or abs(a[2] - b[2]) > 1e-6:
                fail(f"base mesh is not symmetric at vertex {v}")
        self.base_m = [tuple(c * DM for c in self.V[v]) for v in self.pack_src]

    def build_triangles(self):
        tris = []
        P = self.base_m
        for f in self.F["body"]:
            q = [self.pack_of[i] for i in f]
            if len(q) == 3:
                tris.append(tuple(q))
                continue
            if len(q) != 4:
                fail("body face with more than 4 corners")
            a, b, c, d = q
            d1 = dot(sub(P[a], P[c]), sub(P[a], P[c]))
            d2 = dot(sub(P[b], P[d]), sub(P[b], P[d]))
            if d1 <= d2:
                tris += [(a, b, c), (a, c, d)]
            else:
                tris += [(a, b, d), (b, c, d)]
        # Closed 2-manifold: every edge used exactly twice, once in each direction.
        edges = {}
        for t in tris:
            for k in range(3):
                e = (t[k], t[(k + 1) % 3])
                edges[e] = edges.get(e, 0) + 1
        bad = sum(1 for (a, b), n in edges.items() if n != 1 or edges.get((b, a), 0) != 1)
        if bad:
            fail(f"the body group is not a closed, consistently wound surface ({bad} bad edges)")
        self.tris = tris
        vol = 0.0
        for a, b, c in tris:
            pa, pb, pc = P[a], P[b], P[c]
            vol += (pa[0] * (pb[1] * pc[2] - pb[2] * pc[1]) - pa[1] * (pb[0] * pc[2] - pb[2] * pc[0])
                    + pa[2] * (pb[0] * pc[1] - pb[1] * pc[0])) / 6.0
        if vol <= 0:
            fail("the body faces are wound inwards")
        self.base_volume = vol

    # --- targets -------------------------------------------------------------------------------------
    def dense(self, rel):
        """A target as a flat [x0, y0, z0, x1, ...] list over the pack vertices, decimetres."""
        arr = [0.0] * (3 * len(self.pack_src))
        pof = self.pack_of
        for v, x, y, z in zip(*self.w.target(rel)):
            p = pof.get(v)
            if p is not None:
                arr[3 * p] = x
                arr[3 * p + 1] = y
                arr[3 * p + 2] = z
        return arr

    def quantise(self, arr, name):
        """Dense pack-vertex deltas (dm) -> sorted [(halfIndex, (qx, qy, qz))] of the non-zero ones.
        Stores the symmetric part: each right vertex gets the mean of its own delta and its left partner's
        mirrored delta (midline vertices: x = 0). All targets used are exactly symmetric but two (old,
        max muscle, max weight, min height, male and female: ~60 shoulder vertex pairs differ by up to
        10 mm); those are symmetrised and listed in the summary."""
        ox, oy, oz, mx, my, mz = self.sym_index
        hs = 0.5 * DM / QUANT_STEP_M
        qx = [round((arr[i] - arr[j]) * hs) for i, j in zip(ox, mx)]
        qy = [round((arr[i] + arr[j]) * hs) for i, j in zip(oy, my)]
        qz = [round((arr[i] + arr[j]) * hs) for i, j in zip(oz, mz)]
        worst = max(max(abs(arr[i] + arr[j]) for i, j in zip(ox, mx)),
                    max(abs(arr[i] - arr[j]) for i, j in zip(oy, my)),
                    max(abs(arr[i] - arr[j]) for i, j in zip(oz, mz)))
        if worst > 1.0 / (2.0 * hs):  # more than half a step
            self.symmetrised.append((name, worst * DM * 1000))
        out = [(h, q) for h, q in enumerate(zip(qx, qy, qz)) if q[0] or q[1] or q[2]]
        if out and max(max(abs(c) for c in q) for _, q in out) > 32767:
            fail(f"target {name} moves a vertex more than 1.6 m")
        return out

    def add_target(self, name, entries):
        """Stores a quantised target once; returns its index, or -1 when it is empty."""
        if not entries:
            return -1
        key = struct.pack(f"<{len(entries) * 4}i", *[x for h, q in entries for x in (h,) + q])
        if key in self.target_keys:
            idx = self.target_keys[key]
            self.target_aliases[idx].append(name)
            return idx
        idx = len(self.targets)
        self.targets.append((name, entries))
        self.target_keys[key] = idx
        self.target_aliases.append([name])
        return idx

    def build_targets(self):
        self.targets, self.target_keys, self.target_aliases = [], {}, []
        self.symmetrised = []
        self.macro = []
        for gi, (g, _) in enumerate(GENDERS):
            for ai, (a, _) in enumerate(AGES):
                r1, r2, r3 = (self.dense(f"macrodetails/{r}-{g}-{a}") for r in RACES)
                mix = [(x + y + z) / 3.0 for x, y, z in zip(r1, r2, r3)]
                t = self.add_target(f"race-mix-{g}-{a}", self.quantise(mix, f"race mix {g} {a}"))
                if t >= 0:
                    self.macro.append((KIND_RACE, gi, ai, 0, 0, 0, t))
                for mi, (m, _) in enumerate(MUSCLES):
                    for wi, (wt, _) in enumerate(WEIGHTS):
                        combo = f"{g}-{a}-{m}-{wt}"
                        u = f"macrodetails/universal-{combo}"
                        t = self.add_target(u, self.quantise(self.dense(u), u))
                        if t >= 0:
                            self.macro.append((KIND_UNIVERSAL, gi, ai, mi, wi, 0, t))
                        for vi, h in enumerate(("minheight", "maxheight")):
                            n = f"macrodetails/height/{combo}-{h}"
                            t = self.add_target(n, self.quantise(self.dense(n), n))
                            if t >= 0:
                                self.macro.append((KIND_HEIGHT, gi, ai, mi, wi, vi, t))
                        ideal = self.dense(f"macrodetails/proportions/{combo}-idealproportions")
                        uncommon = self.dense(f"macrodetails/proportions/{combo}-uncommonproportions")
                        mix = [0.5 * (x + y) for x, y in zip(ideal, uncommon)]
                        n = f"proportions-mix-{combo}"
                        t = self.add_target(n, self.quantise(mix, n))
                        if t >= 0:
                            self.macro.append((KIND_PROPORTIONS, gi, ai, mi, wi, 0, t))
        self.macro_target_count = len(self.targets)
        self.modifiers = []
        for name, decr, incr in MODIFIERS:
            ids = []
            for t in (decr, incr):
                ids.append(self.add_target(t, self.quantise(self.dense(t), t)) if t else -1)
            self.modifiers.append((name, ids[0], ids[1]))

    # --- rig, weights, labels ------------------------------------------------------------------------
    def end_position(self, bone, end):
        return mean([self.V[v] for v in self.bone_ends[bone][end]])

    def build_skin(self):
        data = json.loads(self.w.read("rigs/standard/weights.game_engine.json"))
        if data.get("license") != "CC0":
            fail("weights.game_engine.json is not marked CC0")
        n = len(self.mesh_src)
        folded = [dict() for _ in range(n)]
        dominant_bone = [("", 0.0)] * n
        mesh_of = {v: i for i, v in enumerate(self.mesh_src)}
        for bone, pairs in data["weights"].items():
            j = bone_to_joint(bone)
            for v, wt in pairs:
                i = mesh_of.get(v)
                if i is None or wt <= 0:
                    continue
                folded[i][j] = folded[i].get(j, 0.0) + wt
                if wt > dominant_bone[i][1]:
                    dominant_bone[i] = (bone, wt)
        self.skin_joints, self.skin_weights, self.dominant = [], [], []
        for i in range(n):
            items = sorted(folded[i].items(), key=lambda kv: (-kv[1], kv[0]))[:4]
            if not items:
                fail(f"mesh vertex {i} has no skin weight")
            total = sum(wt for _, wt in items)
            q = [int(round(wt / total * 65535)) for _, wt in items]
            q[0] += 65535 - sum(q)
            joints = [j for j, _ in items]
            while len(joints) < 4:
                joints.append(joints[0])
                q.append(0)
            self.skin_joints.append(joints)
            self.skin_weights.append(q)
            self.dominant.append(items[0][0])
        self.dominant_bone = [b for b, _ in dominant_bone]

    def label_parts(self):
        """Body-part label per mesh vertex, on the base mesh (labels follow the vertices when morphing).
        Limbs, neck and head by the dominant folded joint. The trunk (pelvis- or chest-dominant) by height:
        above the chest joint (~T12) chest in front of the trunk axis and back behind it; below, the waist,
        down to the buttocks line. The buttocks are the rear of the pelvis below that line and the rear
        of the upper thighs (dominated by the thigh bones) above the gluteal fold."""
        C = lambda n: self.end_position(*JOINT_SOURCES[n])  # noqa: E731
        pelvis, chest, neck = C("pelvis"), C("chest"), C("neck")
        hip_l, knee_l = C("l_hip"), C("l_knee")
        spine4 = mean([self.V[v] for v in self.cubes["joint-spine-4"]])
        spine3 = mean([self.V[v] for v in self.cubes["joint-spine-3"]])
        thigh_len = hip_l[1] - knee_l[1]
        # The top of the buttocks (the iliac crests) is about where the lowest lumbar joint cube sits;
        # the gluteal fold lies about a fifth of the thigh length below the hip joints.
        buttock_top = spine4[1]
        gluteal_fold = hip_l[1] - 0.2 * thigh_len
        axis = sorted([pelvis, spine4, spine3, chest, C("neck")], key=lambda p: p[1])

        def axis_z(y):
            if y <= axis[0][1]:
                return axis[0][2]
            for a, b in zip(axis, axis[1:]):
                if y <= b[1]:
                    t = (y - a[1]) / (b[1] - a[1])
                    return a[2] + t * (b[2] - a[2])
            return axis[-1][2]

        simple = {J["neck"]: "neck", J["head"]: "head"}
        for s in "lr":
            simple[J[f"{s}_shoulder"]] = "upperArms"
            simple[J[f"{s}_elbow"]] = "forearms"
            simple[J[f"{s}_wrist"]] = "hands"
            simple[J[f"{s}_knee"]] = "legs"
            simple[J[f"{s}_ankle"]] = "feet"
            simple[J[f"{s}_toe"]] = "feet"
        parts = []
        for i, v in enumerate(self.mesh_src):
            p = self.V[v]
            j = self.dominant[i]
            if j in simple:
                parts.append(P[simple[j]])
                continue
            if j in (J["l_hip"], J["r_hip"]):
                hip = hip_l if j == J["l_hip"] else (-hip_l[0], hip_l[1], hip_l[2])
                behind = p[2] < hip[2] - 0.15 * abs(p[0] - hip[0])  # rear half of the thigh section
                parts.append(P["buttocks"] if behind and p[1] > gluteal_fold else P["thighs"])
                continue
            # Trunk: pelvis or chest dominant.
            if p[1] >= chest[1]:
                parts.append(P["chest"] if p[2] >= axis_z(p[1]) else P["back"])
            elif p[1] >= buttock_top or p[2] >= axis_z(p[1]):
                parts.append(P["waist"])
            else:
                parts.append(P["buttocks"])
        present = set(parts)
        missing = [n for n in PARTS if P[n] not in present]
        if missing:
            fail(f"no vertex labelled {', '.join(missing)}")
        self.parts = parts

    # --- output --------------------------------------------------------------------------------------
    def encode_target(self, name, entries):
        half = len(self.half_src)
        nb = struct.pack("<H", len(name.encode())) + name.encode()
        mask_size = (half + 7) // 8
        if mask_size + 6 * len(entries) <= 8 * len(entries):
            mask = bytearray(mask_size)
            for h, _ in entries:
                mask[h >> 3] |= 1 << (h & 7)
            body = bytes(mask) + struct.pack(f"<{3 * len(entries)}h", *[c for _, q in entries for c in q])
            return nb + struct.pack("<BI", 0, len(entries)) + body
        body = b"".join(struct.pack("<H3h", h, *q) for h, q in entries)
        return nb + struct.pack("<BI", 1, len(entries)) + body

    def write(self, out_path, wheel_sha):
        nm, nr, nh = len(self.mesh_src), len(self.rig_src), len(self.half_src)
        sections = []
        info = {
            "what": "chairfit body pack: MakeHuman base mesh body group, macro and local targets, "
                    "game_engine rig joints and skin weights folded onto 18 joints, body-part labels",
            "source": f"{WHEEL_NAME} (sha256 {wheel_sha}): {DATA}** only",
            "license": "CC0-1.0 (MakeHuman / MPFB2 data). See NOTICE.",
            "format": FORMAT_VERSION, "units": "metres, Y up, facing +Z, left at +X",
            "meshVertices": nm, "rigVertices": nr, "halfVertices": nh, "triangles": len(self.tris),
            "targets": len(self.targets), "macroEntries": len(self.macro), "modifiers": len(self.modifiers),
            "quantStep_m": QUANT_STEP_M, "ages": [a for a, _ in AGES],
            "aliases": {self.targets[i][0]: al[1:] for i, al in enumerate(self.target_aliases) if len(al) > 1},
        }
        sections.append((b"INFO", json.dumps(info, sort_keys=True).encode()))
        vert = struct.pack("<IIIf", nm, nr, nh, QUANT_STEP_M) + struct.pack(f"<{nm + nr}H", *self.half_ref)
        vert += b"\0" * (-len(vert) % 4)
        half_base = [self.base_m[self.pack_of[v]] for v in self.half_src]
        vert += struct.pack(f"<{3 * nh}f", *[c for p in half_base for c in p])
        sections.append((b"VERT", vert))
        sections.append((b"TRIS", struct.pack("<I", len(self.tris)) +
                         struct.pack(f"<{3 * len(self.tris)}H", *[i for t in self.tris for i in t])))
        tg = struct.pack("<I", len(self.targets)) + b"".join(self.encode_target(n, e) for n, e in self.targets)
        sections.append((b"TGTS", tg))
        mac = b""
        for anchors in (GENDERS, AGES, MUSCLES, WEIGHTS):
            mac += struct.pack(f"<B{len(anchors)}f", len(anchors), *[a for _, a in anchors])
        mac += struct.pack("<I", len(self.macro)) + b"".join(struct.pack("<6BH", *e) for e in self.macro)
        sections.append((b"MACR", mac))
        mods = struct.pack("<I", len(self.modifiers))
        for name, d, i in self.modifiers:
            mods += struct.pack("<H", len(name)) + name.encode() + struct.pack("<ii", d, i)
        sections.append((b"MODS", mods))
        rig = struct.pack("<I", len(RIG_BONES))
        for b in RIG_BONES:
            rig += struct.pack("<H", len(b)) + b.encode()
            for vs in self.bone_ends[b]:
                rig += struct.pack(f"<H{len(vs)}H", len(vs), *[self.pack_of[v] for v in vs])
        for j in JOINTS:
            bone, end = JOINT_SOURCES[j]
            rig += struct.pack("<BB", RIG_BONES.index(bone), end)
        sections.append((b"RIG ", rig))
        skin = bytes(j for row in self.skin_joints for j in row)
        skin += struct.pack(f"<{4 * nm}H", *[x for row in self.skin_weights for x in row])
        sections.append((b"SKIN", skin))
        sections.append((b"PART", bytes(self.parts)))

        table_size = 12 * len(sections)
        offset = 64 + table_size
        table, payload = b"", b""
        for tag, data in sections:
            pad = -offset % 4
            payload += b"\0" * pad
            offset += pad
            table += tag + struct.pack("<II", offset, len(data))
            payload += data
            offset += len(data)
        body = table + payload
        size = 64 + len(body)
        crc = zlib.crc32(body) & 0xFFFFFFFF
        header = MAGIC + struct.pack("<II", FORMAT_VERSION, 64) + bytes.fromhex(wheel_sha)
        header += struct.pack("<IIII", crc, size, len(sections), 0)
        assert len(header) == 64
        os.makedirs(os.path.dirname(out_path) or ".", exist_ok=True)
        tmp = out_path + ".tmp"
        with open(tmp, "wb") as f:
            f.write(header + body)
        os.replace(tmp, out_path)
        return size, {tag.decode(): len(data) for tag, data in sections}


def sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wheel", default=os.path.join(ROOT, ".cache", WHEEL_NAME))
    ap.add_argument("--out", default=os.path.join(ROOT, "public", "data", "body-pack.bin"))
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    t0 = time.time()
    if not os.path.exists(args.wheel):
        fail(f"{args.wheel} not found (python3 -m pip download --no-deps anny==0.6.2 -d .cache)")
    sha = sha256_of(args.wheel)
    if sha != WHEEL_SHA256:
        fail(f"{args.wheel} has sha256 {sha}, expected {WHEEL_SHA256}")
    b = Builder(Wheel(args.wheel))
    b.build_vertices()
    b.build_triangles()
    b.build_targets()
    b.build_skin()
    b.label_parts()
    size, sizes = b.write(args.out, sha)
    if not args.quiet:
        counts = [0] * len(PARTS)
        for p in b.parts:
            counts[p] += 1
        print(f"build_body_pack: wrote {os.path.relpath(args.out, ROOT)}: {size:,} bytes in {time.time() - t0:.1f} s")
        print(f"  mesh {len(b.mesh_src)} vertices, {len(b.tris)} triangles, base volume {b.base_volume * 1000:.1f} L; "
              f"{len(b.rig_src)} rig vertices; {len(b.half_src)} half-mesh vertices")
        print(f"  {len(b.targets)} targets ({b.macro_target_count} macro from {len(b.macro)} combinations, "
              f"{len(b.targets) - b.macro_target_count} local in {len(b.modifiers)} modifiers), ages "
              f"{', '.join(a for a, _ in AGES)}")
        print("  sections: " + ", ".join(f"{k.strip()} {v:,}" for k, v in sizes.items()))
        for name, mm in b.symmetrised:
            print(f"  symmetrised {name} (left/right differed by up to {mm:.1f} mm)")
        print("  parts: " + ", ".join(f"{PARTS[i]} {c}" for i, c in enumerate(counts)))


if __name__ == "__main__":
    main()
