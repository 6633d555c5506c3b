#pragma once
// What every scene generator (scene_generator.cpp, scene_generator_clutter.cpp) draws alike:
// rounded sizes and positions, household colours, and an object's shape (private to
// world_model/src).
#include <array>
#include <cmath>

#include "octoclear/world_model/scene_generator.h"
#include "random.h"

namespace octoclear::world_model::detail {

/// Sizes are rounded to 1 mm and positions to 0.1 mm so scene.json stays readable; the rounded
/// values are the ones tested for gaps and support.
inline double roundTo(double v, double step) { return std::round(v / step) * step; }

/// Household colours (cans, cups, bottles, cartons), drawn at random.
inline constexpr std::array<Color, 12> kHouseholdPalette = {{{200, 30, 30},
                                                             {30, 110, 200},
                                                             {240, 200, 40},
                                                             {40, 160, 70},
                                                             {240, 240, 235},
                                                             {250, 130, 20},
                                                             {130, 60, 170},
                                                             {90, 60, 40},
                                                             {20, 20, 25},
                                                             {170, 170, 180},
                                                             {230, 120, 160},
                                                             {60, 200, 200}}};

/// A shape drawn from config's shapes and size ranges (sizes rounded to 1 mm; a box's x side
/// the longer one).
Shape drawShape(const GeneratorConfig& config, Rng& rng);

}  // namespace octoclear::world_model::detail
