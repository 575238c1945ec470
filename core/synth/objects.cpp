#include "gts/synth/objects.h"

#include <cstdio>

#include "gts/synth/meshes.h"

namespace gts::synth {

namespace {

// What the i-th training object is. The pattern guarantees every category early (so even the
// 6-object preset has a large occluder, a small object to hide, a look-alike pair and a
// low-texture object) and mirrors Willow's mix of boxes, cans and bottles at 35 objects.
enum class Role {
  LargeBox,
  Box,
  SmallBox,
  LowTextureBox,
  Can,
  SmallCan,
  LowTextureCan,
  Bottle,
  LookAlike
};
Role roleOf(int i) {
  static const Role kPattern[12] = {Role::LargeBox,  Role::Can,           Role::Bottle,
                                    Role::LookAlike, Role::LowTextureBox, Role::SmallCan,
                                    Role::Box,       Role::Bottle,        Role::LookAlike,
                                    Role::Box,       Role::LowTextureCan, Role::SmallBox};
  return kPattern[i % 12];
}
Role imposterRole(int j) {
  static const Role kPattern[6] = {Role::LookAlike, Role::Box,      Role::Can,
                                   Role::Bottle,    Role::LargeBox, Role::SmallCan};
  return kPattern[j % 6];
}

void buildMesh(ObjectSpec& o, const PhotoLibrary& photos) {
  auto mesh = std::make_shared<Mesh>();
  if (o.kind == ObjectKind::Box) {
    const Atlas atlas = boxAtlas(o.width, o.depth);
    *mesh = makeBoxMesh(o.width, o.depth, o.height, atlas);
    mesh->texture = makeBoxTexture(o.design, o.width, o.depth, o.height, atlas, photos);
  } else if (o.kind == ObjectKind::Can) {
    const Atlas atlas = latheAtlas();
    *mesh = makeLatheMesh(canProfile(o.radius(), o.height), 48, atlas);
    mesh->texture = makeCanTexture(o.design, o.radius(), o.height, atlas, photos);
  } else {
    const Atlas atlas = latheAtlas();
    const double h = o.height, r = o.radius();
    const double shoulder = 0.55 * h, neck = 0.78 * h;
    const double neckR = std::max(0.011, 0.35 * r);
    *mesh = makeLatheMesh(bottleProfile(r, h, neckR, shoulder, neck), 48, atlas);
    const double capStart = neck + 0.6 * (h - neck);
    mesh->texture = makeBottleTexture(o.design, r, h, 0.12 * h, 0.5 * h, capStart, atlas, photos);
  }
  o.mesh = std::move(mesh);
}

ObjectSpec makeObject(Role role, std::uint64_t seed, const PhotoLibrary& photos) {
  Rng rng(seed);
  ObjectSpec o;
  o.design.layoutSeed = rng.next();
  o.design.hue = rng.uniform(0, 360);
  o.design.saturation = rng.uniform(0.55, 0.95);
  // Some textured objects carry a picture panel when photos were given.
  const bool wantsPhoto = rng.chance(0.4);
  const int photoIndex = rng.uniformInt(0, 1 << 20);
  switch (role) {
    case Role::LargeBox:
      o.kind = ObjectKind::Box;
      o.width = rng.uniform(0.14, 0.22), o.depth = rng.uniform(0.05, 0.09);
      o.height = rng.uniform(0.2, 0.28);
      break;
    case Role::Box:
    case Role::LowTextureBox:
    case Role::LookAlike: {
      o.kind = ObjectKind::Box;
      // Varied proportions: upright packs, flat wide boxes and near-cubes.
      const int shape = rng.uniformInt(0, 2);
      if (shape == 0) {
        o.width = rng.uniform(0.08, 0.16), o.depth = rng.uniform(0.04, 0.08),
        o.height = rng.uniform(0.12, 0.22);
      } else if (shape == 1) {
        o.width = rng.uniform(0.14, 0.2), o.depth = rng.uniform(0.09, 0.14),
        o.height = rng.uniform(0.04, 0.07);
      } else {
        o.width = rng.uniform(0.07, 0.11), o.depth = rng.uniform(0.07, 0.11),
        o.height = rng.uniform(0.07, 0.12);
      }
      break;
    }
    case Role::SmallBox:
      o.kind = ObjectKind::Box;
      o.width = rng.uniform(0.05, 0.08), o.depth = rng.uniform(0.03, 0.05),
      o.height = rng.uniform(0.04, 0.08);
      break;
    case Role::Can:
    case Role::LowTextureCan:
      o.kind = ObjectKind::Can;
      o.width = 2 * rng.uniform(0.03, 0.045), o.height = rng.uniform(0.09, 0.16);
      break;
    case Role::SmallCan:
      o.kind = ObjectKind::Can;
      o.width = 2 * rng.uniform(0.025, 0.032), o.height = rng.uniform(0.05, 0.08);
      break;
    case Role::Bottle:
      o.kind = ObjectKind::Bottle;
      o.width = 2 * rng.uniform(0.03, 0.045), o.height = rng.uniform(0.18, 0.28);
      break;
  }
  if (o.isLathe()) o.depth = o.width;
  o.design.lowTexture = role == Role::LowTextureBox || role == Role::LowTextureCan;
  if (o.design.lowTexture) o.design.saturation = rng.uniform(0.15, 0.5);
  if (wantsPhoto && !photos.empty() && !o.design.lowTexture) o.design.photo = photoIndex;
  return o;
}

// A look-alike: same shape and layout as `base`, hue turned by 70-290 degrees.
ObjectSpec makeLookAlike(const ObjectSpec& base, int baseIndex, std::uint64_t seed) {
  Rng rng(seed);
  ObjectSpec o = base;
  o.family = baseIndex;
  o.design.hue = base.design.hue + rng.uniform(70, 290);
  o.mesh.reset();
  return o;
}

std::string nameOf(const ObjectSpec& o) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%02d%s%s", toString(o.kind), o.id,
                o.design.lowTexture ? "_plain" : "", o.family >= 0 ? "_lookalike" : "");
  return buf;
}

}  // namespace

const char* toString(ObjectKind k) {
  switch (k) {
    case ObjectKind::Box:
      return "box";
    case ObjectKind::Can:
      return "can";
    case ObjectKind::Bottle:
      return "bottle";
  }
  return "object";
}

Eigen::AlignedBox3d ObjectSpec::bounds() const {
  return Eigen::AlignedBox3d(mesh->minCorner().cast<double>(), mesh->maxCorner().cast<double>());
}

std::vector<ObjectSpec> buildCatalogue(const SynthOptions& options, const PhotoLibrary& photos) {
  std::vector<ObjectSpec> out;
  const int total = options.objects + options.imposters;
  out.reserve(total);
  for (int i = 0; i < total; ++i) {
    const bool imposter = i >= options.objects;
    const int local = imposter ? i - options.objects : i;
    const std::uint64_t seed =
        mixSeed(options.seed, tag(imposter ? Stream::Imposter : Stream::Object), local);
    const Role role = imposter ? imposterRole(local) : roleOf(local);
    ObjectSpec o;
    if (role == Role::LookAlike) {
      // Training look-alikes copy the object 3 places earlier; imposter look-alikes copy a
      // training object, which makes them the hardest negatives.
      const int base = imposter ? (options.objects > 0 ? local % options.objects : -1) : i - 3;
      if (base >= 0) {
        o = makeLookAlike(out[base], base, seed);
      } else {
        o = makeObject(Role::Box, seed, photos);
      }
    } else {
      o = makeObject(role, seed, photos);
    }
    o.id = i + 1;
    o.imposter = imposter;
    o.name = nameOf(o);
    buildMesh(o, photos);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace gts::synth
