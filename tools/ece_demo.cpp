// The embedded demo's driver: plays the depth camera (the simulated one of common/render —
// a stand-in for hardware, rendering the Sec. 7.2.2 bin with a pile of tennis balls),
// waits for the perception process's ECE graph, asks the grasp planner process for a
// plan, and prints the strategy; the hybrid automaton is written as Soma XML.
//   ece_demo [--domain N] [--scene FILE] [--object T] [--end-effector E] [--out FILE]
//            [--timeout S] [--check-motion BOOL]
// The DDS domain is --domain N, else $ECE_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0.
#include "common/bus/bus.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/render/depth_camera.hpp"
#include "common/render/scene.hpp"

#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

namespace bus = ece::bus;
using namespace std::chrono_literals;

namespace {

const char* kindName(ece::msg::EcKind k) {
  switch (k) {
    case ece::msg::EC_SURFACE: return "surface";
    case ece::msg::EC_WALL: return "wall";
    case ece::msg::EC_CORNER: return "corner";
    case ece::msg::EC_EDGE: return "edge";
    case ece::msg::EC_PILE: return "pile";
    case ece::msg::EC_OBJECT: return "object";
  }
  return "?";
}

const char* stepName(ece::msg::StepAction a) {
  switch (a) {
    case ece::msg::STEP_MOVE_HAND: return "MoveHand";
    case ece::msg::STEP_CONNECT_PILE: return "ConnectPile";
    case ece::msg::STEP_GRASP_OBJECT: return "GraspObject";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ECE embedded demo driver"};
  std::string scene_file, object = "tennis_ball_60g", hand = "rbo_hand2", out = "grasp_plan.xml";
  double timeout_s = 30;
  bool check_motion = true;
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id (default $ECE_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--scene", scene_file, "scene YAML (default: the built-in bin with a pile of tennis balls)");
  app.add_option("--object", object, "object type to pick");
  app.add_option("--end-effector", hand);
  app.add_option("--out", out, "where to write the hybrid automaton (Soma XML)");
  app.add_option("--timeout", timeout_s, "seconds to wait for each process (default 30)")
      ->check(CLI::Range(0.001, 86400.0));
  app.add_option("--check-motion", check_motion,
                 "ask the grasp planner to plan approach and slide (motion_planner process)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // like `ece`: 2 for bad flags
  }
  const auto timeout = std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));

  try {
    const auto scene =
        scene_file.empty() ? ece::render::defaultBinScene() : ece::render::loadSceneFile(scene_file).value();
    auto cloud = ece::render::renderCloud(scene);
    cloud.stamp_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    const auto cloud_msg = ece::convert::toMsg(ece::encodePointCloud2(cloud));
    std::cout << "camera (simulated): " << cloud.width << "x" << cloud.height << " cloud in " << cloud.frame_id << ", "
              << cloud_msg.data().size() / 1024 << " KiB\n";

    bus::ParticipantOptions options;
    options.name = "demo";
    options.domain_id = domain;
    auto p = bus::createParticipant(options);
    bus::Publisher<ece::msg::PointCloud> camera(*p, bus::topics::kPoints);
    bus::Subscriber<ece::msg::EceGraph> graphs(*p, bus::topics::kEceGraph);
    bus::Client<ece::msg::GraspRequest, ece::msg::GraspPlan> planner(*p, bus::topics::kGraspRequest,
                                                                     bus::topics::kGraspReply, "demo");
    if (!camera.waitForSubscribers(1, timeout))
      throw std::runtime_error("no perception process subscribed to ece/points");
    // Camera data is best effort: repeat the frame until perception answers.
    std::optional<ece::msg::EceGraph> graph;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!graph && std::chrono::steady_clock::now() < deadline) {
      camera.publish(cloud_msg);
      graph = graphs.takeFor(1s);
    }
    if (!graph) throw std::runtime_error("perception published no ECE graph (see its log / ece/health)");
    std::cout << "perception: ECE graph with " << graph->nodes().size() << " nodes, " << graph->edges().size()
              << " edges\n";
    for (const auto& n : graph->nodes()) {
      std::cout << "  " << n.id() << " (" << kindName(n.kind()) << ")";
      if (n.kind() == ece::msg::EC_PILE)
        std::cout << " cardinality " << n.pile_cardinality() << " of " << n.object_type();
      if (n.kind() == ece::msg::EC_CORNER) std::cout << " angle " << n.corner_angle_deg() << " deg";
      std::cout << "\n";
    }
    if (!planner.waitForServer(timeout))
      throw std::runtime_error("no grasp planner process answered on ece/grasp/request");
    ece::msg::GraspRequest req;
    req.object_type(object);
    req.end_effector(hand);
    req.mode(ece::msg::SELECT_BEST);
    req.check_motion(check_motion);
    std::string err;
    std::optional<ece::msg::GraspPlan> plan;
    // The planner may not have taken in the graph we just saw yet: ask again briefly.
    for (int attempt = 0; attempt < 20; ++attempt) {
      plan = planner.call(req, timeout, &err);
      if (!plan || plan->success() || plan->error().find("no ECE graph") == std::string::npos) break;
      std::this_thread::sleep_for(250ms);
    }
    if (!plan) throw std::runtime_error("grasp planner: " + err);
    if (!plan->success()) throw std::runtime_error("grasp planner refused: " + plan->error());
    std::cout << "grasp planner: p = " << plan->strategy().probability() << ", hand yaw "
              << plan->strategy().hand_yaw_deg() << " deg\n";
    for (const auto& s : plan->strategy().steps()) {
      std::cout << "  " << stepName(s.action()) << "(" << s.from_node() << (s.from_node().empty() ? "" : ", ")
                << s.to_node() << ")\n";
    }
    const char* phases[] = {"approach", "slide"};
    for (std::size_t i = 0; i < plan->trajectories().size(); ++i) {
      const ece::msg::Policy& t = plan->trajectories()[i];
      const auto& a = t.nodes().front().belief().mean().q();
      const auto& b = t.nodes().back().belief().mean().q();
      std::cout << "motion planner (" << t.planner() << "): " << (i < 2 ? phases[i] : "phase") << " with "
                << t.edges().size() << " actions, hand (" << a[0] << ", " << a[1] << ", " << a[2] << ") -> (" << b[0]
                << ", " << b[1] << ", " << b[2] << ") m\n";
    }
    if (check_motion && plan->trajectories().empty())
      std::cout << "motion planner: not reached (geometric checks only)\n";
    std::cout << "hybrid automaton: " << plan->automaton().modes().size() << " modes, "
              << plan->automaton().switches().size() << " switches -> " << out << "\n";
    std::ofstream(out) << plan->automaton_xml();
  } catch (const std::exception& e) {
    std::cerr << "demo: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
