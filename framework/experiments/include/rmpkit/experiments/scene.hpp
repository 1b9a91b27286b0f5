// The scene of an experiment for viewers: what `rmpkit view` draws a run with and what the live page draws a session
// with (scene.json in every run's output directory; the format: web/README.md).
//
//   std::string json = rmpkit::sceneJson(configuration);   // set-up: makes a controller, pushes q0 forward
#pragma once

#include <string>

#include "rmpkit/configuration.hpp"

namespace rmpkit {

/// The scene as a JSON object's text: the robot (its URDF text, joints with their q index, collision bodies with
/// their meshes, the meshes its visuals name), the obstacles with their motions, the surfaces the task maps draw
/// (WorldDrawing), the goals' world frames at q0, the mission policies, H's coordinate names. Set-up only (allocates;
/// reads mesh files; throws Error only for a robot file that cannot be read).
std::string sceneJson(const Configuration& configuration);

}  // namespace rmpkit
