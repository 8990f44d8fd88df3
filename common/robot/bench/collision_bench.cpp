// collision_bench --panda DIR [--count N] [--seed K] [--tolerance M] [--wall-x X]
// Cost of CollisionChecker::check() for the Panda with its sphere model (DIR/panda_arm.urdf)
// and with its collision meshes (DIR/panda_arm_meshes.urdf), over the same N uniform random
// configurations (seed K): in free space (self-collision only) and with a wall whose -x face
// is at x = X (default 0.4 m; the arm reaches 0.85 m), no link sensing. Also the cost of
// constructing and cloning a checker and of one linkSurfaceDistance. Prints one JSON object;
// BENCHMARKS.md records the figures.
#include "common/robot/collision.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using ece::robot::CollisionChecker;
using ece::robot::Environment;
using ece::robot::RobotModel;
using ece::robot::Validity;

double microseconds(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

// us per check and the share of each outcome.
nlohmann::json run(CollisionChecker& checker, const std::vector<Eigen::VectorXd>& qs) {
  for (std::size_t i = 0; i < std::min<std::size_t>(200, qs.size()); ++i) checker.check(qs[i]);  // warm caches
  std::map<Validity, int> outcomes;
  const auto start = Clock::now();
  for (const auto& q : qs) ++outcomes[checker.check(q).reason];
  const double us = microseconds(Clock::now() - start) / static_cast<double>(qs.size());
  nlohmann::json share;
  for (const auto& [v, n] : outcomes) share[ece::robot::toString(v)] = static_cast<double>(n) / qs.size();
  return {{"us_per_check", us}, {"outcomes", share}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("CollisionChecker::check() cost: Panda spheres vs meshes");
  std::string panda;
  int count = 20000;
  unsigned seed = 1;
  double tolerance = 0.01, wall_x = 0.4;
  app.add_option("--panda", panda, "folder with panda_arm.urdf and panda_arm_meshes.urdf")->required();
  app.add_option("--count", count, "random configurations")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "random seed");
  app.add_option("--tolerance", tolerance, "contact tolerance [m]")->check(CLI::PositiveNumber);
  app.add_option("--wall-x", wall_x, "x of the wall's -x face [m]");
  CLI11_PARSE(app, argc, argv);

  Environment free_space, wall_env;
  ece::robot::Obstacle wall;
  wall.name = "wall";
  wall.X_WO.translation() = Eigen::Vector3d(wall_x + 0.1, 0, 0.5);
  wall.size = Eigen::Vector3d(0.2, 2, 2);
  wall_env.obstacles.push_back(wall);

  nlohmann::json out = {{"count", count}, {"seed", seed}, {"tolerance", tolerance}, {"wall_x", wall_x}};
  std::map<std::string, nlohmann::json> results;
  for (const std::string name : {"spheres", "meshes"}) {
    const std::string file = panda + (name == "spheres" ? "/panda_arm.urdf" : "/panda_arm_meshes.urdf");
    std::shared_ptr<const RobotModel> model;
    try {
      model = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(file));
    } catch (const std::exception& e) {
      std::cerr << "collision_bench: " << e.what() << "\n";
      return 1;
    }
    std::mt19937_64 rng(seed);  // the same configurations for both models
    std::vector<Eigen::VectorXd> qs(static_cast<std::size_t>(count), Eigen::VectorXd(model->dof()));
    for (auto& q : qs)
      for (int i = 0; i < model->dof(); ++i)
        q[i] = std::uniform_real_distribution<double>(model->lowerLimits()[i], model->upperLimits()[i])(rng);

    const auto t0 = Clock::now();
    CollisionChecker free_checker(model, free_space, {}, tolerance);
    const double construct_ms = microseconds(Clock::now() - t0) / 1e3;
    CollisionChecker wall_checker(model, wall_env, {}, tolerance);
    const int clones = 200;
    const auto t1 = Clock::now();
    for (int i = 0; i < clones; ++i) {
      CollisionChecker c = wall_checker.clone();
      (void)c;
    }
    const double clone_us = microseconds(Clock::now() - t1) / clones;
    // linkSurfaceDistance: the hand link to the wall's -x face (surface 1), for the same
    // configurations (the last placement is cached per q, so each is a fresh one).
    const int hand = model->linkIndex("panda_link7");
    Eigen::Vector3d p_robot, p_env;
    bool penetrating = false;
    const std::size_t n_distance = std::min<std::size_t>(qs.size(), 2000);
    const auto t2 = Clock::now();
    for (std::size_t i = 0; i < n_distance; ++i)
      wall_checker.linkSurfaceDistance(qs[i], hand, 1, &p_robot, &p_env, &penetrating);
    const double distance_us = microseconds(Clock::now() - t2) / static_cast<double>(n_distance);

    int shapes = 0;
    for (const auto& l : model->links()) shapes += static_cast<int>(l.collision.size());
    results[name] = {{"urdf", file},
                     {"summary", model->loadSummary()},
                     {"shapes", shapes},
                     {"self_collision_pairs", free_checker.selfCollisionPairs().size()},
                     {"construct_ms", construct_ms},
                     {"clone_us", clone_us},
                     {"link_surface_distance_us", distance_us},
                     {"free", run(free_checker, qs)},
                     {"wall", run(wall_checker, qs)}};
  }
  out["spheres"] = results["spheres"];
  out["meshes"] = results["meshes"];
  out["meshes_over_spheres"] = {{"free", results["meshes"]["free"]["us_per_check"].get<double>() /
                                             results["spheres"]["free"]["us_per_check"].get<double>()},
                                {"wall", results["meshes"]["wall"]["us_per_check"].get<double>() /
                                             results["spheres"]["wall"]["us_per_check"].get<double>()}};
  std::cout << out.dump(2) << "\n";
  return 0;
}
