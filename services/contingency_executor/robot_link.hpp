#pragma once
// The robot over DDS (README "Robot interface"): RobotInterface for the process. Commands go
// out on ece/robot_command; joint states, wrenches and contact events are decoded by
// wire.hpp on the vendor's threads and kept as the latest readings, stamped with the
// executor's own clock when they arrive (sensor silence is judged on that clock, not the
// robot's). A sample that does not decode is reported (rate-limited) and dropped: a robot
// that only sends bad samples goes silent, and a run stops.

#include "common/bus/bus.hpp"
#include "common/convert/planning.hpp"
#include "services/contingency_executor/executor.hpp"
#include "services/contingency_executor/wire.hpp"

#include <functional>
#include <mutex>
#include <string>

namespace ece::executor {

class RobotLink : public RobotInterface {
 public:
  using Clock = std::function<double()>;
  using Reporter = std::function<void(const std::string& source, const std::string& why)>;

  RobotLink(bus::Participant& participant, const robot::RobotModel& model, Clock clock, Reporter report)
      : joint_names_(model.jointNames()),
        clock_(std::move(clock)),
        report_(std::move(report)),
        commands_(participant, bus::topics::kRobotCommand),
        joints_(
            participant, bus::topics::kJointStates, [this](msg::JointState&& m) { onJoints(m); }, bad("joint_states")),
        wrenches_(
            participant, bus::topics::kWrench, [this](msg::WrenchStamped&& m) { onWrench(m); }, bad("wrench")),
        contacts_(
            participant, bus::topics::kContactEvents, [this](msg::ContactEvent&& m) { onContact(m); },
            bad("contact_events")) {}

  void send(const RobotCommand& command) override {
    msg::RobotCommand m = toMsg(command);
    m.header().stamp(bus::timeNow());
    m.sequence_number(++sequence_);
    commands_.publish(m);
  }

  RobotReadings readings() const override {
    std::lock_guard lock(mutex_);
    return readings_;
  }

  std::uint64_t commandsSent() const { return sequence_; }

 private:
  std::function<void(const std::string&)> bad(const std::string& topic) {
    return [this, topic](const std::string& why) { report_("input:ece/" + topic, why); };
  }

  void onJoints(const msg::JointState& m) {
    auto s = fromMsg(m, joint_names_);
    if (!s) {
      report_("input:ece/joint_states", s.error());
      return;
    }
    const double now = clock_();
    std::lock_guard lock(mutex_);
    Eigen::VectorXd qdot;
    if (s->qdot.size() > 0) {
      qdot = s->qdot;
    } else if (readings_.has_joints && readings_.q.size() == s->q.size()) {
      // No velocities on the wire: difference the positions, on the robot's stamps when
      // they advance (less jitter than arrival times), else on arrival times.
      double dt = static_cast<double>(s->stamp_ns - last_stamp_ns_) * 1e-9;
      if (!(dt > 0)) dt = now - readings_.joints_received_s;
      qdot = dt > 0 ? Eigen::VectorXd((s->q - readings_.q) / dt) : readings_.qdot;
    } else {
      qdot = Eigen::VectorXd::Zero(s->q.size());
    }
    last_stamp_ns_ = s->stamp_ns;
    readings_.has_joints = true;
    readings_.joints_received_s = now;
    readings_.q = s->q;
    readings_.qdot = qdot;
  }

  void onWrench(const msg::WrenchStamped& m) {
    auto w = fromMsg(m);
    if (!w) {
      report_("input:ece/wrench", w.error());
      return;
    }
    const double now = clock_();
    std::lock_guard lock(mutex_);
    readings_.has_wrench = true;
    readings_.wrench_received_s = now;
    readings_.wrench_EE = *w;
  }

  void onContact(const msg::ContactEvent& m) {
    auto c = ece::convert::fromMsg(m.contact_state(), "contact_state");
    if (!c) {
      report_("input:ece/contact_events", c.error());
      return;
    }
    std::lock_guard lock(mutex_);
    readings_.contacts = std::move(*c);
    ++readings_.contact_events;
  }

  const std::vector<std::string> joint_names_;
  Clock clock_;
  Reporter report_;
  mutable std::mutex mutex_;
  RobotReadings readings_;
  std::int64_t last_stamp_ns_ = 0;
  std::atomic<std::uint64_t> sequence_{0};
  bus::Publisher<msg::RobotCommand> commands_;
  bus::Subscriber<msg::JointState> joints_;
  bus::Subscriber<msg::WrenchStamped> wrenches_;
  bus::Subscriber<msg::ContactEvent> contacts_;
};

}  // namespace ece::executor
