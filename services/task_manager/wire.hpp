#pragma once
// The task manager's wire adapter: the messages it reads and writes (idl/Task.idl,
// Grasp.idl, Execution.idl) <-> its domain types (task_manager.hpp). Library
// ece_task_manager_wire; conventions as common/convert. The grasp planner's and executor's
// messages are spoken here as a client does, without their services' code.

#include "common/convert/convert.hpp"
#include "services/task_manager/task_manager.hpp"

#include <ece/msg/Execution.h>
#include <ece/msg/Grasp.h>
#include <ece/msg/Task.h>

namespace ece::task {

// Carries every field over; checking the order is TaskManager::offer's job.
Order fromMsg(const ece::msg::TaskOrder& msg);
ece::msg::TaskOrder toMsg(const Order& order);

ece::msg::TaskState toMsg(TaskState state);
// header.stamp is left to the caller.
ece::msg::TaskStatus toMsg(const TaskStatus& status);

// request and header are left to the bus Client.
ece::msg::GraspRequest toMsg(const GraspQuery& query);
// Never fails: a reply that claims success but carries an invalid automaton becomes a
// failed reply naming the field ("invalid GraspPlan: automaton: modes[0].name is empty").
GraspPlanReply fromMsg(const ece::msg::GraspPlan& msg);

// The approach policy stays empty: the grasp planner's plans are run from the automaton.
ece::msg::ExecuteRequest toMsg(const ExecuteCall& call);
ExecuteOutcome fromMsg(const ece::msg::ExecuteResult& msg);

// received_ns: when it arrived (Clock time).
HeldSample fromMsg(const ece::msg::HeldObjects& msg, std::int64_t received_ns);

}  // namespace ece::task
