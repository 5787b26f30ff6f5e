#pragma once
// Private to core: the `skills` section of a vehicle.
#include "bondline/core/parameter_reader.hpp"
#include "bondline/core/skill_parameters.hpp"

namespace bondline::loaders {

SkillParameters readSkills(ParameterReader reader);

}  // namespace bondline::loaders
