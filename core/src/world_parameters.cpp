#include "bondline/core/world_parameters.hpp"

#include "bondline/core/units.hpp"
#include "bondline/core/parameter_loaders.hpp"

namespace bondline {

std::vector<BridgeElement> defaultBridge() {
  const SurfaceMaterial concrete{1e5, 1e3, 0.8, Vector3(0.62, 0.62, 0.60)};
  std::vector<BridgeElement> bridge;
  // Pier: its -x face is the vertical wall at x = 6 m.
  bridge.push_back({"pier_wall", Vector3(7.0, 0.0, 4.0), Vector3(2.0, 4.0, 8.0), Quaternion::Identity(), concrete});
  // Deck: underside at z = 8 m.
  bridge.push_back({"deck", Vector3(0.0, 0.0, 8.4), Vector3(20.0, 8.0, 0.8), Quaternion::Identity(), concrete});
  // Girder hanging under the deck, pitched 22 degrees so that its lower face's
  // outward normal is 68 degrees below the horizontal, facing -x.
  bridge.push_back({"girder", Vector3(1.0, 2.5, 7.6), Vector3(3.0, 0.8, 0.6),
                    quaternionFromEuler(0.0, degreesToRadians(22.0), 0.0),
                    SurfaceMaterial{2e5, 2e3, 0.6, Vector3(0.55, 0.50, 0.48)}});
  return bridge;
}

namespace loaders {

SurfaceMaterial readMaterial(ParameterReader& reader, const SurfaceMaterial& defaults) {
  SurfaceMaterial material;
  material.stiffness = reader.number("stiffness", positive("N/m", defaults.stiffness, "contact stiffness"));
  material.damping = reader.number("damping", nonNegative("N s/m", defaults.damping, "contact damping"));
  material.friction = reader.number("friction", nonNegative("", defaults.friction, "Coulomb friction coefficient"));
  material.color = reader.vector3("color", NumberRule{"", {}, {}, 0.0, 1.0, {}, "linear RGB in [0, 1]"}, defaults.color);
  return material;
}

Quaternion readOrientation(ParameterReader& reader, std::string_view key, std::string_view description) {
  const Vector3 rpy = reader.vector3(key, NumberRule{"deg", {}, {}, -360.0, 360.0, {}, description}, Vector3::Zero());
  return quaternionFromEuler(degreesToRadians(rpy.x()), degreesToRadians(rpy.y()), degreesToRadians(rpy.z()));
}

WorldParameters readWorld(ParameterReader reader) {
  WorldParameters defaults;
  WorldParameters world;
  world.step_s = reader.number("step_s", NumberRule{"s", defaults.step_s, {}, 1e-4, 0.01, {}, "physics step"});
  world.gravity = reader.number("gravity", nonNegative("m/s^2", defaults.gravity, "gravitational acceleration"));
  {
    ParameterReader ground = reader.section("ground", false, "the ground plane z = 0");
    world.ground = readMaterial(ground, defaults.ground);
  }
  if (reader.has("bridge")) {
    for (ParameterReader& element_reader : reader.list("bridge", false, "bridge elements (boxes)")) {
      BridgeElement element;
      element.name = element_reader.text("name", std::nullopt, {}, "unique element name");
      element.center = element_reader.vector3("center", NumberRule{"m", {}, {}, {}, {}, {}, "box centre"}, std::nullopt);
      element.size = element_reader.vector3("size", NumberRule{"m", {}, 0.0, {}, {}, {}, "box extents"}, std::nullopt);
      element.orientation = readOrientation(element_reader, "rpy_deg", "roll, pitch, yaw of the box");
      element.material = readMaterial(element_reader, SurfaceMaterial{});
      for (const BridgeElement& other : world.bridge) {
        if (other.name == element.name) element_reader.fail("name", "duplicate element name '" + element.name + "'");
      }
      world.bridge.push_back(element);
    }
  } else {
    reader.list("bridge", false, "bridge elements (boxes); absent = the reference bridge");
    world.bridge = defaultBridge();
  }
  {
    ParameterReader wind = reader.section("wind", false, "steady wind plus gusts");
    world.wind.steady = wind.vector3("steady", NumberRule{"m/s", {}, {}, {}, {}, {}, "steady wind, world"}, Vector3::Zero());
    world.wind.gust_standard_deviation = wind.number("gust_standard_deviation", nonNegative("m/s", 0.0, "gust strength per axis"));
    world.wind.gust_time_constant = wind.number("gust_time_constant", positive("s", 2.0, "gust correlation time"));
  }
  {
    ParameterReader bond = reader.section("bond", false, "when the resin bonds the sensor to the surface");
    const BondParameters d;
    BondParameters& b = world.bond;
    b.required_overlap = bond.number("required_overlap", between("", d.required_overlap, 0.0, 1.0, "fraction of the contact face over a bondable film"));
    b.minimum_film_m = bond.number("minimum_film_m", nonNegative("m", d.minimum_film_m, "thinnest resin film that bonds (thinner is overspray)"));
    b.worklife_s = bond.number("worklife_s", positive("s", d.worklife_s, "resin open time: contact must start within it"));
    b.cure_s = bond.number("cure_s", positive("s", d.cure_s, "time under force the bond needs"));
    b.force_min_n = bond.number("force_min_n", nonNegative("N", d.force_min_n, "lowest force that cures"));
    b.force_max_n = bond.number("force_max_n", positive("N", d.force_max_n, "highest force that cures"));
    b.max_interruption_s = bond.number("max_interruption_s", nonNegative("s", d.max_interruption_s, "total time out of contact or window forgiven"));
    if (b.force_max_n <= b.force_min_n) bond.fail("force_max_n", "must be above force_min_n");
  }
  return world;
}

}  // namespace loaders
}  // namespace bondline
