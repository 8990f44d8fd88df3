// The PDDL export is checked by parsing it back (no PDDL tool is installable on Debian):
// a small s-expression reader, a check of the declarations, and an interpreter for the
// STRIPS + numeric-fluent subset we emit. The interpreter replays the planner's plan and
// also searches the exported problem exhaustively: its optimum must equal the planner's.
#include "services/grasp_planner/pddl_export.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cctype>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace ece::grasp {
namespace {

using test::tableScene;
using test::WallSetup;

struct SExpr {
  std::string atom;  // non-empty for atoms
  std::vector<SExpr> list;
  bool isAtom() const { return !atom.empty(); }
  const SExpr* find(const std::string& head) const {  // child list starting with head
    for (const SExpr& c : list) {
      if (!c.isAtom() && !c.list.empty() && c.list[0].atom == head) return &c;
    }
    return nullptr;
  }
};

class Reader {
 public:
  explicit Reader(const std::string& text) : s_(text) {}
  SExpr parseAll() {
    skip();
    SExpr e = parse();
    skip();
    if (pos_ != s_.size()) throw std::runtime_error("trailing text at " + std::to_string(pos_));
    return e;
  }

 private:
  void skip() {
    while (pos_ < s_.size()) {
      if (std::isspace(static_cast<unsigned char>(s_[pos_]))) {
        ++pos_;
      } else if (s_[pos_] == ';') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }
  SExpr parse() {
    skip();
    if (pos_ >= s_.size()) throw std::runtime_error("unexpected end");
    SExpr e;
    if (s_[pos_] == '(') {
      ++pos_;
      for (skip(); pos_ < s_.size() && s_[pos_] != ')'; skip()) e.list.push_back(parse());
      if (pos_ >= s_.size()) throw std::runtime_error("unbalanced parentheses");
      ++pos_;
      return e;
    }
    if (s_[pos_] == ')') throw std::runtime_error("unexpected ) at " + std::to_string(pos_));
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_])) && s_[pos_] != '(' &&
           s_[pos_] != ')')
      ++pos_;
    e.atom = s_.substr(start, pos_ - start);
    return e;
  }
  std::string s_;
  std::size_t pos_ = 0;
};

std::string ground(const SExpr& e, const std::map<std::string, std::string>& bind) {
  if (e.isAtom()) return bind.count(e.atom) ? bind.at(e.atom) : e.atom;
  std::string out = "(";
  for (std::size_t i = 0; i < e.list.size(); ++i) out += (i ? " " : "") + ground(e.list[i], bind);
  return out + ")";
}

struct State {
  std::set<std::string> facts;
  std::map<std::string, double> fluents;
  bool operator<(const State& o) const { return std::tie(facts, fluents) < std::tie(o.facts, o.fluents); }
};

struct Action {
  std::string name;
  std::vector<std::string> params;
  SExpr pre;
  SExpr eff;
};

class Interpreter {
 public:
  Interpreter(const SExpr& domain, const SExpr& problem) {
    for (const SExpr& c : domain.list) {
      if (!c.isAtom() && !c.list.empty() && c.list[0].atom == ":action") {
        Action a;
        a.name = c.list[1].atom;
        for (std::size_t i = 2; i + 1 < c.list.size(); i += 2) {
          if (c.list[i].atom == ":parameters") {
            for (const SExpr& p : c.list[i + 1].list) {
              if (p.atom != "-" && p.atom.front() == '?') a.params.push_back(p.atom);
            }
          } else if (c.list[i].atom == ":precondition") {
            a.pre = c.list[i + 1];
          } else if (c.list[i].atom == ":effect") {
            a.eff = c.list[i + 1];
          }
        }
        actions.push_back(a);
      }
    }
    for (const SExpr& o : problem.find(":objects")->list) {
      if (o.atom != ":objects" && o.atom != "-" && o.atom != "ece") objects.push_back(o.atom);
    }
    const SExpr* init = problem.find(":init");
    for (std::size_t i = 1; i < init->list.size(); ++i) {
      const SExpr& f = init->list[i];
      if (f.list[0].atom == "=")
        initial.fluents[ground(f.list[1], {})] = std::stod(f.list[2].atom);
      else
        initial.facts.insert(ground(f, {}));
    }
    goal = problem.find(":goal")->list[1];
  }

  double value(const SExpr& e, const State& s, const std::map<std::string, std::string>& b, bool& defined) const {
    if (e.isAtom()) return std::stod(e.atom);
    const std::string& op = e.list[0].atom;
    if (op == "+" || op == "-" || op == "*") {
      const double x = value(e.list[1], s, b, defined);
      const double y = value(e.list[2], s, b, defined);
      return op == "+" ? x + y : op == "-" ? x - y : x * y;
    }
    const auto it = s.fluents.find(ground(e, b));
    if (it == s.fluents.end()) {
      defined = false;  // PDDL: a comparison on an undefined fluent is false
      return 0.0;
    }
    return it->second;
  }

  bool holds(const SExpr& f, const State& s, const std::map<std::string, std::string>& b) const {
    const std::string& op = f.list[0].atom;
    if (op == "and") {
      for (std::size_t i = 1; i < f.list.size(); ++i) {
        if (!holds(f.list[i], s, b)) return false;
      }
      return true;
    }
    if (op == "not") return !holds(f.list[1], s, b);
    if (op == ">=" || op == ">" || op == "<=" || op == "<" || op == "=") {
      bool defined = true;
      const double x = value(f.list[1], s, b, defined);
      const double y = value(f.list[2], s, b, defined);
      if (!defined) return false;
      return op == ">=" ? x >= y : op == ">" ? x > y : op == "<=" ? x <= y : op == "<" ? x < y : x == y;
    }
    return s.facts.count(ground(f, b)) > 0;
  }

  State apply(const Action& a, const State& s, const std::map<std::string, std::string>& b) const {
    State n = s;
    std::vector<const SExpr*> effects;
    if (a.eff.list[0].atom == "and") {
      for (std::size_t i = 1; i < a.eff.list.size(); ++i) effects.push_back(&a.eff.list[i]);
    } else {
      effects.push_back(&a.eff);
    }
    for (const SExpr* e : effects) {  // deletes before adds (PDDL semantics)
      if (e->list[0].atom == "not") n.facts.erase(ground(e->list[1], b));
    }
    for (const SExpr* e : effects) {
      const std::string& op = e->list[0].atom;
      if (op == "not") continue;
      if (op == "increase" || op == "decrease") {
        bool defined = true;
        const double delta = value(e->list[2], s, b, defined);
        EXPECT_TRUE(defined) << ground(*e, b);
        n.fluents[ground(e->list[1], b)] += op == "increase" ? delta : -delta;
      } else {
        n.facts.insert(ground(*e, b));
      }
    }
    return n;
  }

  const Action& action(const std::string& name) const {
    for (const Action& a : actions) {
      if (a.name == name) return a;
    }
    throw std::runtime_error("no action " + name);
  }

  // Best metric over all plans (breadth-first over the ground actions).
  double bestMetric(const SExpr& metric_expr, int max_depth) const {
    double best = -1e300;
    std::set<State> seen{initial};
    std::vector<State> frontier{initial};
    for (int depth = 0; depth < max_depth && !frontier.empty(); ++depth) {
      std::vector<State> next;
      for (const State& s : frontier) {
        for (const Action& a : actions) {
          std::vector<std::size_t> idx(a.params.size(), 0);
          while (true) {
            std::map<std::string, std::string> b;
            for (std::size_t k = 0; k < idx.size(); ++k) b[a.params[k]] = objects[idx[k]];
            if (holds(a.pre, s, b)) {
              State n = apply(a, s, b);
              if (holds(goal, n, {})) {
                bool defined = true;
                best = std::max(best, value(metric_expr, n, {}, defined));
              }
              if (seen.insert(n).second) next.push_back(n);
            }
            std::size_t k = 0;
            while (k < idx.size() && ++idx[k] == objects.size()) idx[k++] = 0;
            if (k == idx.size()) break;
          }
        }
      }
      frontier = std::move(next);
    }
    return best;
  }

  std::vector<Action> actions;
  std::vector<std::string> objects;
  State initial;
  SExpr goal;
};

class Pddl : public ::testing::Test {
 protected:
  PlannerConfig config = test::defaultConfig();
  GraspPlanner planner{config};
  GraspRequest request;

  SExpr parse(const std::string& text) {
    try {
      return Reader(text).parseAll();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "PDDL does not parse: " << e.what() << "\n" << text;
      return {};
    }
  }

  // Replays the planner's strategy in the exported problem and checks it against the
  // exhaustive optimum of the same problem.
  void crossCheck(const EceGraph& g) {
    const GraspPlanResult r = planner.plan(g, request);
    ASSERT_TRUE(r.success) << r.error;
    const Result<std::string> problem_text = exportPddlProblem(g, config.model, request);
    ASSERT_TRUE(problem_text) << problem_text.error();
    const SExpr domain = parse(exportPddlDomain());
    const SExpr problem = parse(*problem_text);
    Interpreter in(domain, problem);
    State s = in.initial;
    const auto name = [&](const std::string& id) { return id.empty() ? std::string("free-space") : pddlName(id); };
    for (const StrategyStep& step : r.strategy.steps) {
      std::string act;
      std::vector<std::string> args;
      if (step.action == StepAction::kMoveHand) {
        act = "move-hand";
        args = {name(step.from_node), name(step.to_node)};
      } else if (step.action == StepAction::kConnectPile) {
        act = "connect-pile";
        args = {name(step.from_node), name(r.strategy.surface_node), name(step.to_node)};
      } else {
        act = "grasp-object";
        args = {name(step.from_node), name(step.to_node)};
      }
      const Action& a = in.action(act);
      std::map<std::string, std::string> b;
      for (std::size_t k = 0; k < a.params.size(); ++k) b[a.params[k]] = args[k];
      ASSERT_TRUE(in.holds(a.pre, s, b)) << act << " not applicable in " << r.strategy.describe();
      s = in.apply(a, s, b);
    }
    EXPECT_TRUE(in.holds(in.goal, s, {}));
    EXPECT_NEAR(s.fluents["(grasp-score)"], r.strategy.probability, 1e-12);
    EXPECT_EQ(s.fluents["(total-steps)"], r.strategy.stepCount());
    const SExpr* metric = problem.find(":metric");
    ASSERT_NE(metric, nullptr);
    ASSERT_EQ(metric->list[1].atom, "maximize");
    bool defined = true;
    const double ours = in.value(metric->list[2], s, {}, defined);
    EXPECT_NEAR(in.bestMetric(metric->list[2], 6), ours, 1e-12)
        << "the planner's plan is not optimal for the PDDL problem";
  }
};

TEST_F(Pddl, DomainDeclaresTheThesisActionsAndNumericFluent) {
  const SExpr d = parse(exportPddlDomain());
  ASSERT_EQ(d.list.at(0).atom, "define");
  EXPECT_EQ(ground(d.list.at(1), {}), "(domain ece-grasp)");
  const SExpr* req = d.find(":requirements");
  ASSERT_NE(req, nullptr);
  std::set<std::string> reqs;
  for (const SExpr& r : req->list) reqs.insert(r.atom);
  EXPECT_TRUE(reqs.count(":fluents") && reqs.count(":typing") && reqs.count(":strips"));
  const SExpr* functions = d.find(":functions");
  ASSERT_NE(functions, nullptr);
  std::set<std::string> fluents;
  for (const SExpr& f : functions->list) {
    if (!f.isAtom()) fluents.insert(f.list[0].atom);
  }
  EXPECT_EQ(fluents, (std::set<std::string>{"pile-cardinality", "grasp-probability", "grasp-score", "total-steps"}));
  const SExpr* predicates = d.find(":predicates");
  ASSERT_NE(predicates, nullptr);
  std::set<std::string> preds;
  for (const SExpr& p : predicates->list) {
    if (!p.isAtom()) preds.insert(p.list[0].atom);
  }
  EXPECT_TRUE(preds.count("connected") && preds.count("hand"));  // the thesis' P
  std::set<std::string> actions;
  for (const SExpr& c : d.list) {
    if (!c.isAtom() && !c.list.empty() && c.list[0].atom == ":action") {
      actions.insert(c.list[1].atom);
      // Every predicate used in the action is declared.
      std::vector<const SExpr*> todo{&c};
      while (!todo.empty()) {
        const SExpr* e = todo.back();
        todo.pop_back();
        for (const SExpr& k : e->list) {
          if (k.isAtom()) continue;
          todo.push_back(&k);
          const std::string& head = k.list.empty() ? "" : k.list[0].atom;
          if (head.empty() || head.front() == '?' || head.front() == ':') continue;
          static const std::set<std::string> ops{
              "and", "not", ">=", ">", "<", "<=", "=", "increase", "decrease", "-", "+", "*"};
          if (ops.count(head)) continue;
          EXPECT_TRUE(preds.count(head) || fluents.count(head)) << head << " undeclared in " << c.list[1].atom;
        }
      }
    }
  }
  EXPECT_EQ(actions, (std::set<std::string>{"move-hand", "connect-pile", "grasp-object"}));
}

TEST_F(Pddl, ProblemListsEveryNodeEdgeAndCardinality) {
  const EceGraph g = tableScene(5, WallSetup::kReachable);
  const Result<std::string> text = exportPddlProblem(g, config.model, request);
  ASSERT_TRUE(text) << text.error();
  const SExpr p = parse(*text);
  EXPECT_EQ(ground(*p.find(":domain"), {}), "(:domain ece-grasp)");
  std::set<std::string> objects;
  for (const SExpr& o : p.find(":objects")->list) objects.insert(o.atom);
  for (const EceNode& n : g.nodes) EXPECT_TRUE(objects.count(pddlName(n.id))) << n.id;
  EXPECT_TRUE(objects.count("free-space"));
  std::set<std::string> init;
  for (const SExpr& f : p.find(":init")->list) init.insert(ground(f, {}));
  for (const EceEdge& e : g.edges) {
    EXPECT_TRUE(init.count("(connected " + pddlName(g.nodes[e.from].id) + " " + pddlName(g.nodes[e.to].id) + ")"));
  }
  EXPECT_TRUE(init.count("(= (pile-cardinality p) 5)"));
  EXPECT_TRUE(init.count("(connected p p)"));  // a granular ECE is connected with itself
  EXPECT_TRUE(init.count("(hand free-space)"));
  EXPECT_TRUE(init.count("(= (grasp-probability w p) 0.95)"));
  // Every grounding of the functions is defined, unusable pairs as an explicit 0, so that
  // planners that treat unset functions differently agree.
  std::vector<std::string> all{"free-space"};
  for (const EceNode& n : g.nodes) all.push_back(pddlName(n.id));
  std::map<std::string, int> defined;
  for (const std::string& f : init) {
    if (f.rfind("(= (grasp-probability ", 0) == 0) ++defined[f.substr(3, f.find(')') - 2)];
  }
  for (const std::string& e : all) {
    for (const std::string& t : all) {
      EXPECT_EQ(defined["(grasp-probability " + e + " " + t + ")"], 1) << e << " " << t;
    }
    EXPECT_EQ(std::count_if(init.begin(), init.end(),
                            [&](const std::string& f) { return f.rfind("(= (pile-cardinality " + e + ")", 0) == 0; }),
              1)
        << e;
  }
  EXPECT_EQ(defined.size(), all.size() * all.size());
  EXPECT_TRUE(init.count("(= (grasp-probability s w) 0)"));
  EXPECT_TRUE(init.count("(= (pile-cardinality w) 0)"));
}

TEST_F(Pddl, PlannerPlansAreOptimalInTheExportedProblem) {
  crossCheck(tableScene(5, WallSetup::kNone));
  crossCheck(tableScene(5, WallSetup::kBeside));
  crossCheck(tableScene(5, WallSetup::kReachable));  // uses connect-pile
  crossCheck(tableScene(25, WallSetup::kReachable));
  crossCheck(tableScene(1, WallSetup::kNone));  // surface grasp
}

TEST_F(Pddl, NamesAreSanitisedAndBadInputReported) {
  EXPECT_EQ(pddlName("Wall 0"), "wall_0");
  EXPECT_EQ(pddlName("0pile"), "n_0pile");
  EXPECT_EQ(pddlName(""), "n_");
  const Result<std::string> empty = exportPddlProblem(EceGraph{}, config.model, request);
  EXPECT_FALSE(empty);
  EXPECT_EQ(empty.error(), "empty ECE graph: no nodes");
  GraspRequest bad = request;
  bad.object_type = "banana";
  EXPECT_EQ(exportPddlProblem(tableScene(5, WallSetup::kNone), config.model, bad).error(),
            "invalid request: object_type \"banana\" is not in the grasp model");
  // Ids that sanitise to the same name stay distinct.
  EceGraph g = tableScene(5, WallSetup::kNone);
  g.nodes[0].id = "a b";
  g.nodes[1].id = "a_b";
  const std::string text = exportPddlProblem(g, config.model, request).value();
  EXPECT_NE(text.find("a_b_1"), std::string::npos);
}

TEST_F(Pddl, WritesBothFiles) {
  const std::string dir = ECE_BINARY_DIR;
  const std::string domain = dir + "/grasp_test_domain.pddl";
  const std::string problem = dir + "/grasp_test_problem.pddl";
  const Status written = writePddlFiles(domain, problem, tableScene(5, WallSetup::kBeside), config.model, request);
  ASSERT_TRUE(written) << written.error();
  std::ifstream d(domain);
  std::stringstream ds;
  ds << d.rdbuf();
  EXPECT_EQ(ds.str(), exportPddlDomain());
  std::ifstream p(problem);
  std::stringstream ps;
  ps << p.rdbuf();
  parse(ps.str());
  EXPECT_EQ(writePddlFiles("/nonexistent/dir/d.pddl", problem, tableScene(5, WallSetup::kBeside), config.model, request)
                .error(),
            "/nonexistent/dir/d.pddl: cannot write");
  EXPECT_EQ(writePddlFiles(domain, problem, EceGraph{}, config.model, request).error(), "empty ECE graph: no nodes");
}

}  // namespace
}  // namespace ece::grasp
