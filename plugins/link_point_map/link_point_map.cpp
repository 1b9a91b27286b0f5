// map/link_point: the world position of a point fixed on a robot link.
//
//   hand:
//     type: map/link_point
//     params: {link: panda_hand_tcp, offset: [0, 0, 0.05]}
#include <rmpkit/plugin.hpp>
#include <rmpkit/task_maps.hpp>

namespace {

const rmpkit::RobotModel& requireRobot(const rmpkit::PluginContext& context) {
  if (!context.robot) throw rmpkit::ParameterError("", "needs a robot, and this tree has none");
  return *context.robot;
}

std::string checkedLink(const rmpkit::PluginContext& context) {
  const std::string& link = context.params.string("link");
  const rmpkit::RobotModel& robot = requireRobot(context);
  if (!robot.findLink(link)) {
    std::vector<std::string> names;
    for (const auto& l : robot.links()) names.push_back(l.name);
    const std::string note = rmpkit::suggestionNote(link, names, "its frames");
    throw rmpkit::ParameterError("link", "robot '" + robot.name() + "' has no frame '" + link + "'",
                                 note.substr(note.find("note: ") + 6));
  }
  return link;
}

/// x = p(q) ∈ R³ (m), a point fixed on a link; J the 3 x nv point Jacobian; J̇ẏ from the kinematics pass.
class LinkPointPlugin : public rmpkit::LinkPointMap {
 public:
  static rmpkit::ParamSchema schema() {
    rmpkit::ParamSchema s;
    s.string("link", "the link (frame) the point is fixed on").required();
    s.vector("offset", 3, "the point in the link's frame", "m").defaultsTo(std::vector<double>{0, 0, 0});
    return s;
  }
  explicit LinkPointPlugin(const rmpkit::PluginContext& context)
      : LinkPointMap(requireRobot(context), checkedLink(context), context.params.vector("offset")) {}
};

}  // namespace

RMPKIT_PLUGIN_LIBRARY(rmpkit::taskMapPlugin<LinkPointPlugin>("map/link_point",
                                                             "world position of a point fixed on a link (3-D, m)"))
