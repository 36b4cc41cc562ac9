#pragma once
// The scene as the geomech engines' inputs (geomech/engine.h): materials in the scene's (name)
// order, the section geometry, the schedule, the initial stress and the mdem options.
#include <vector>

#include "apps/scene.h"
#include "geomech/engine.h"
#include "geomech/polygon.h"

namespace fourd::apps {

geomech::Polygon to_polygon(const std::vector<scene::Point>& pts);
geomech::GeomechInputs engine_inputs(const scene::Scene& s);

}  // namespace fourd::apps
