#include "core/bt/internal/executor.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "core/bt/internal/builtin_nodes.h"

namespace btrl::bt {
namespace internal {

const bool kNeverSet = false;
const bool kAlwaysSet = true;

void ReportUnsetRead(NodeContext* ctx, int port) {
  if (ctx != nullptr && ctx->executor != nullptr) ctx->executor->OnUnsetRead(ctx->node, port);
}

namespace {

// Where a handle of the value's type points: the alternative, or the object a CustomValue holds.
void* ValueAddress(PortValue& v) {
  if (auto* c = std::get_if<CustomValue>(&v)) return c->get();
  return std::visit([](auto& x) -> void* { return &x; }, v);
}

}  // namespace

Executor::Executor(std::shared_ptr<const Tree> tree, const InstanceOptions& opts)
    : tree_(std::move(tree)),
      ct_(*tree_->compiled_),
      host_(opts.host),
      params_(opts.params),
      observer_(opts.observer),
      clock_(opts.clock != nullptr ? opts.clock : &own_clock_) {}

StatusOr<std::unique_ptr<Executor>> Executor::Create(std::shared_ptr<const Tree> tree,
                                                     const InstanceOptions& opts) {
  std::unique_ptr<Executor> e(new Executor(std::move(tree), opts));
  BTRL_RETURN_IF_ERROR(e->Build());
  return e;
}

Status Executor::Build() {
  // Everything handles point into is sized here, once, before any handle is made.
  const size_t n = ct_.nodes.size();
  slots_.reserve(ct_.slots.size());
  for (const SlotDef& def : ct_.slots) {
    if (def.initial) {
      slots_.push_back(Slot{*def.initial, true});
    } else {
      slots_.push_back(Slot{DefaultValue(ValueType{def.type, def.custom}), false});
    }
    slots_.back().dynamic = !def.port_typed;
  }
  declared_.reserve(ct_.slots.size());
  for (const SlotDef& def : ct_.slots) declared_.push_back(def.declared ? 1 : 0);
  learn_ = ct_.learn_initial;
  contexts_.resize(n);
  nodes_.resize(n);
  leaves_.reserve(n);
  for (const auto& [key, slot] : ct_.root_keys) blackboard_.AddTreeEntry(key, &slots_[slot]);

  for (size_t i = 0; i < n; ++i) {
    const CompiledNode& d = ct_.nodes[i];
    RtNode& r = nodes_[i];
    contexts_[i] = NodeContext{this, static_cast<int>(i)};
    r.kind = d.kind;
    r.num_children = static_cast<int32_t>(d.children.size());
    r.children = d.children.data();
    r.an_index = d.an_index;
    r.cond = d.conditions;
    r.dispatch = d.conditions >= 0 ? NodeKind::kConditioned : d.kind;
    const NodeInit init(this, static_cast<int>(i));
    if (d.manifest != nullptr) {
      auto leaf = d.manifest->build(init, host_, *d.manifest);
      if (!leaf.ok()) {
        return Status(leaf.status().code(), ct_.Where(d) + leaf.status().message());
      }
      r.leaf = leaf->get();
      if (d.kind == NodeKind::kUserControl || d.kind == NodeKind::kUserDecorator) {
        auto* parent = static_cast<ParentNode*>(r.leaf);
        parent->exec_ = this;
        parent->node_ = static_cast<int32_t>(i);
      }
      leaves_.push_back(std::move(leaf).value());
    } else if (!d.ports->empty()) {
      r.arg0 = init.Input<int>((*d.ports)[0].name());
      if (d.ports->size() > 1) r.arg1 = init.Input<int>((*d.ports)[1].name());
      for (const PortBinding& b : d.bindings) {
        r.dynamic_args = r.dynamic_args || b.kind == PortBinding::Kind::kBlackboard;
      }
    }
    if (!init_error_.ok()) return init_error_;
    if (pending_fail_) return error_;  // a constructor read an unset blackboard entry
  }
  return Status::Ok();
}

PortAccess Executor::Bind(int node, std::string_view port, const ValueType& type, bool write) {
  const CompiledNode& d = ct_.nodes[node];
  const PortList& ports = *d.ports;
  auto fail = [&](const std::string& why) {
    if (init_error_.ok()) {
      init_error_ = InvalidArgumentError(ct_.Where(d) + "node " + d.id + " asks for port '" +
                                         std::string(port) + "' " + why);
    }
    return PortAccess{};
  };
  size_t k = 0;
  while (k < ports.size() && ports[k].name() != port) ++k;
  if (k == ports.size()) return fail("which it does not declare in ProvidedPorts()");
  const PortInfo& p = ports[k];
  if (!(p.value_type() == type)) {
    return fail("as " + type.name() + ", but declares it " + p.type_name());
  }
  if (write ? !p.writes() : !p.reads()) {
    return fail(std::string(write ? "to write" : "to read") + ", but it is an " +
                PortDirectionName(p.direction()) + " port");
  }
  const PortBinding& b = d.bindings[k];
  const bool* always = &kAlwaysSet;
  switch (b.kind) {
    case PortBinding::Kind::kUnconnected:
      return PortAccess{};
    case PortBinding::Kind::kLiteral:
      // Literals live in the shared, immutable tree; only Input handles (read-only) reach here.
      return PortAccess{ValueAddress(const_cast<PortValue&>(ct_.literals[b.index])),
                        const_cast<bool*>(always), nullptr, &contexts_[node], static_cast<int>(k)};
    case PortBinding::Kind::kLearnable:
      return PortAccess{&learn_[b.index], const_cast<bool*>(always), nullptr, &contexts_[node],
                        static_cast<int>(k)};
    case PortBinding::Kind::kBlackboard:
      return PortAccess{ValueAddress(slots_[b.index].value), &slots_[b.index].set,
                        &slots_[b.index].seq,
                        &contexts_[node], static_cast<int>(k)};
  }
  return PortAccess{};
}

std::string Executor::Describe(int32_t i) const {
  const CompiledNode& d = ct_.nodes[i];
  std::string s = ct_.Where(d) + "node " + d.id;
  if (d.name != d.id) s += " '" + d.name + "'";
  return s + " (" + d.path + ")";
}

void Executor::ReportStatus(const RtNode& n, NodeStatus s) {
  const int uid = static_cast<int>(&n - nodes_.data()) + 1;
  status_observer_->OnStatusChange(StatusChange{clock_->NowMicros(), uid, n.status, s});
}

void Executor::RecordError(Status s) {
  if (error_.ok()) error_ = std::move(s);
}

void Executor::Fail(Status s) {
  RecordError(std::move(s));
  fatal_ = true;
}

void Executor::OnUnsetRead(int node, int port) {
  const CompiledNode& d = ct_.nodes[node];
  RecordError(FailedPreconditionError(Describe(node) + ": input port '" +
                                      (*d.ports)[port].name() + "' reads blackboard entry " +
                                      d.bindings[port].key + ", which is not set"));
  pending_fail_ = true;
}

NodeStatus Executor::TickRoot() {
  if (fatal_) return status_ = NodeStatus::kFailure;
  NodeStatus s = NodeStatus::kFailure;
  try {
    s = Tick(0);
  } catch (const std::exception& e) {
    Fail(InternalError(Describe(current_) + ": threw during the tick: " + e.what()));
  } catch (...) {
    Fail(InternalError(Describe(current_) + ": threw a non-standard exception during the tick"));
  }
  if (fatal_) {
    SafeHalt();
    return status_ = NodeStatus::kFailure;
  }
  status_ = s;
  if (IsCompleted(s)) SetStatus(nodes_[0], NodeStatus::kIdle);  // the next Tick starts over
  return s;
}

void Executor::HaltRoot() {
  SafeHalt();
  if (!fatal_) status_ = NodeStatus::kIdle;
}

void Executor::SafeHalt() {
  try {
    HaltNode(0);
  } catch (const std::exception& e) {
    Fail(InternalError(Describe(current_) + ": threw while halting: " + e.what()));
  } catch (...) {
    Fail(InternalError(Describe(current_) + ": threw while halting"));
  }
  // After a throw some nodes may be left running; nothing may think so any more.
  if (fatal_) {
    for (RtNode& n : nodes_) SetStatus(n, NodeStatus::kIdle);
  }
}

// Inlined into Tick so that a node without conditions costs what it did before they existed.
// Leaves never return SKIPPED (the engine turns it into a fault), so they store their status
// directly; after a fatal error, control nodes keep the RUNNING marks they set on entry, so that
// the halt that follows reaches every running descendant.
[[gnu::always_inline]] inline NodeStatus Executor::Dispatch(RtNode& n, int32_t i, NodeKind kind) {
  current_ = i;
  NodeStatus s;
  switch (kind) {
    case NodeKind::kCondition:
      s = TickCondition(n, i);
      SetStatus(n, s);
      return s;
    case NodeKind::kSyncAction: s = TickSyncAction(n, i); goto leaf;
    case NodeKind::kStatefulAction: s = TickStatefulAction(n, i); goto leaf;
    case NodeKind::kAlwaysSuccess: s = TickConstant(i, NodeStatus::kSuccess); goto leaf;
    case NodeKind::kAlwaysFailure: s = TickConstant(i, NodeStatus::kFailure); goto leaf;
    case NodeKind::kConditioned: return TickConditioned(n, i);
    case NodeKind::kSequence: s = TickSequential(n, NodeStatus::kFailure); break;
    case NodeKind::kSequenceWithMemory: s = TickSequenceWithMemory(n); break;
    case NodeKind::kReactiveSequence: s = TickReactive(n, NodeStatus::kFailure); break;
    case NodeKind::kFallback: s = TickSequential(n, NodeStatus::kSuccess); break;
    case NodeKind::kReactiveFallback: s = TickReactive(n, NodeStatus::kSuccess); break;
    case NodeKind::kParallel: s = TickParallel(n, i); break;
    case NodeKind::kInverter: s = TickMapped(n, NodeStatus::kFailure, NodeStatus::kSuccess); break;
    case NodeKind::kForceSuccess:
      s = TickMapped(n, NodeStatus::kSuccess, NodeStatus::kSuccess);
      break;
    case NodeKind::kForceFailure:
      s = TickMapped(n, NodeStatus::kFailure, NodeStatus::kFailure);
      break;
    case NodeKind::kRetryUntilSuccessful: s = TickLoop(n, i, NodeStatus::kSuccess); break;
    case NodeKind::kRepeat: s = TickLoop(n, i, NodeStatus::kFailure); break;
    case NodeKind::kKeepRunningUntilFailure:
      s = TickMapped(n, NodeStatus::kRunning, NodeStatus::kFailure);
      break;
    case NodeKind::kTimeout: s = TickTimeout(n, i); break;
    case NodeKind::kDelay: s = TickDelay(n, i); break;
    case NodeKind::kSubTree: s = TickSubTree(n); break;
    case NodeKind::kScript: s = TickScript(i); break;
    case NodeKind::kScriptCondition: s = TickScriptCondition(i); break;
    case NodeKind::kSetBlackboard: s = TickSetBlackboard(i); break;
    case NodeKind::kUnsetBlackboard: s = TickUnsetBlackboard(i); break;
    case NodeKind::kSleep: s = TickSleep(n, i); break;
    case NodeKind::kWasEntryUpdated: s = TickWasEntryUpdated(n, i); break;
    case NodeKind::kAsyncSequence: s = TickAsync(n, NodeStatus::kFailure); break;
    case NodeKind::kAsyncFallback: s = TickAsync(n, NodeStatus::kSuccess); break;
    case NodeKind::kParallelAll: s = TickParallelAll(n, i); break;
    case NodeKind::kIfThenElse: s = TickIfThenElse(n); break;
    case NodeKind::kWhileDoElse: s = TickWhileDoElse(n); break;
    case NodeKind::kTryCatch: s = TickTryCatch(n); break;
    case NodeKind::kSwitch: s = TickSwitch(n, i); break;
    case NodeKind::kRunOnce: s = TickRunOnce(n, i); break;
    case NodeKind::kPrecondition: s = TickPrecondition(n, i); break;
    case NodeKind::kLoop: s = TickQueueLoop(n, i); break;
    case NodeKind::kSkipUnlessUpdated: s = TickEntryUpdated(n, i, NodeStatus::kSkipped); break;
    case NodeKind::kWaitValueUpdate: s = TickEntryUpdated(n, i, NodeStatus::kRunning); break;
    case NodeKind::kUserControl:
    case NodeKind::kUserDecorator: s = TickUserParent(n, i); break;
    default: s = NodeStatus::kFailure; break;
  }
  // A skipped node stays idle (BT.CPP).
  if (!fatal_) [[likely]] SetStatus(n, s == NodeStatus::kSkipped ? NodeStatus::kIdle : s);
  return s;
leaf:
  if (!fatal_) [[likely]] SetStatus(n, s);
  return s;
}

NodeStatus Executor::Tick(int32_t i) {
  RtNode& n = nodes_[i];
  return Dispatch(n, i, n.dispatch);
}

bool Executor::RunScript(int32_t i, int32_t k, ScriptValue* result) {
  const Status s = EvalScript(ct_.scripts[k], Env(), result);
  if (s.ok()) [[likely]] return true;
  RecordError(InvalidArgumentError(Describe(i) + ": " + s.message()));
  return false;
}

bool Executor::ScriptIsTrue(int32_t i, int32_t k, bool* truth) {
  ScriptValue v;
  if (!RunScript(i, k, &v)) return false;
  auto t = ScriptTruth(v);
  if (!t.ok()) {
    RecordError(InvalidArgumentError(Describe(i) + ": script \"" + ct_.scripts[k].text +
                                     "\": " + t.status().message()));
    return false;
  }
  *truth = *t;
  return true;
}

// BT.CPP's executeTick with scripts: the pre-conditions, in the order _failureIf, _successIf,
// _skipIf, _while, are checked when the node is idle (and _while also while it runs: false halts
// it and skips it); the first that decides replaces the tick. After a tick that finished
// (SUCCESS / FAILURE, also one decided by a pre-condition), _onSuccess or _onFailure, then _post.
// A script that fails to evaluate fails the node (and is recorded in error()).
NodeStatus Executor::TickConditioned(RtNode& n, int32_t i) {
  const NodeConditions& c = ct_.conditions[n.cond];
  NodeStatus s = NodeStatus::kIdle;
  bool decided = false;
  for (int k = 0; k < NodeConditions::kNumPre && !decided; ++k) {
    if (c.pre[k] < 0) continue;
    bool truth = false;
    if (n.status == NodeStatus::kIdle) {
      if (!ScriptIsTrue(i, c.pre[k], &truth)) {
        s = NodeStatus::kFailure;
        decided = true;
      } else if (truth && k == NodeConditions::kFailureIf) {
        s = NodeStatus::kFailure;
        decided = true;
      } else if (truth && k == NodeConditions::kSuccessIf) {
        s = NodeStatus::kSuccess;
        decided = true;
      } else if (truth && k == NodeConditions::kSkipIf) {
        s = NodeStatus::kSkipped;
        decided = true;
      } else if (!truth && k == NodeConditions::kWhile) {
        s = NodeStatus::kSkipped;
        decided = true;
      }
    } else if (n.status == NodeStatus::kRunning && k == NodeConditions::kWhile) {
      if (!ScriptIsTrue(i, c.pre[k], &truth)) {
        HaltChild(i);
        s = NodeStatus::kFailure;
        decided = true;
      } else if (!truth) {
        HaltChild(i);
        s = NodeStatus::kSkipped;
        decided = true;
      }
    }
  }
  if (decided) {
    current_ = i;
    if (!fatal_) SetStatus(n, s == NodeStatus::kSkipped ? NodeStatus::kIdle : s);
  } else {
    s = Dispatch(n, i, n.kind);
  }
  if (IsCompleted(s) && !fatal_) {
    ScriptValue ignored;
    const int32_t on = c.post[s == NodeStatus::kSuccess ? NodeConditions::kOnSuccess
                                                         : NodeConditions::kOnFailure];
    if (on >= 0) RunScript(i, on, &ignored);
    if (c.post[NodeConditions::kPost] >= 0) RunScript(i, c.post[NodeConditions::kPost], &ignored);
  }
  return s;
}

NodeStatus Executor::LeafFault(int32_t i, NodeStatus returned, const char* callback) {
  if (pending_fail_) {
    pending_fail_ = false;  // OnUnsetRead recorded the reason
  } else {
    RecordError(InternalError(Describe(i) + ": " + callback + "() returned " +
                              NodeStatusName(returned) + ", which this kind of node may not return"));
  }
  return NodeStatus::kFailure;
}

NodeStatus Executor::TickCondition(RtNode& n, int32_t i) {
  const NodeStatus s = static_cast<ConditionNode*>(n.leaf)->Check();
  if (IsCompleted(s) && !pending_fail_) [[likely]] return s;
  return LeafFault(i, s, "Check");
}

NodeStatus Executor::TickSyncAction(RtNode& n, int32_t i) {
  if (n.an_index > 0 || observer_ != nullptr) {
    if (!StartAction(i)) return NodeStatus::kFailure;
  }
  NodeStatus s = static_cast<SyncActionNode*>(n.leaf)->Run();
  if (!IsCompleted(s) || pending_fail_) [[unlikely]] s = LeafFault(i, s, "Run");
  if (observer_ != nullptr) EndAction(i, s, /*halted=*/false);
  return s;
}

NodeStatus Executor::TickStatefulAction(RtNode& n, int32_t i) {
  auto* leaf = static_cast<StatefulActionNode*>(n.leaf);
  NodeStatus s;
  const char* callback;
  if (n.status == NodeStatus::kIdle) {
    if (n.an_index > 0 || observer_ != nullptr) {
      if (!StartAction(i)) return NodeStatus::kFailure;
    }
    s = leaf->OnStart();
    callback = "OnStart";
  } else if (n.status == NodeStatus::kRunning) {
    s = leaf->OnRunning();
    callback = "OnRunning";
  } else {
    return n.status;  // finished and not reset by its parent: BT.CPP returns the old result
  }
  if (s == NodeStatus::kIdle || s == NodeStatus::kSkipped || pending_fail_) [[unlikely]] {
    // The engine fails it; if it thinks it is running, stop what it started.
    if (s == NodeStatus::kRunning) leaf->OnHalted();
    s = LeafFault(i, s, callback);
  }
  if (observer_ != nullptr && s != NodeStatus::kRunning) EndAction(i, s, /*halted=*/false);
  return s;
}

NodeStatus Executor::TickConstant(int32_t i, NodeStatus result) {
  if (observer_ != nullptr) {
    if (!StartAction(i)) return NodeStatus::kFailure;
    EndAction(i, result, /*halted=*/false);
  }
  return result;
}

// A registered ControlNode / DecoratorNode. It is marked RUNNING while its Tick() runs, so that a
// fatal error's halt reaches the children it started.
NodeStatus Executor::TickUserParent(RtNode& n, int32_t i) {
  auto* p = static_cast<ParentNode*>(n.leaf);
  p->previous_ = n.status;
  SetStatus(n, NodeStatus::kRunning);
  NodeStatus s = p->Tick();
  if (fatal_) [[unlikely]] return NodeStatus::kFailure;
  if (s == NodeStatus::kIdle || pending_fail_) [[unlikely]] {
    if (pending_fail_) {
      pending_fail_ = false;  // OnUnsetRead recorded the reason
    } else {
      RecordError(InternalError(Describe(i) + ": Tick() returned IDLE, which a " +
                                (n.kind == NodeKind::kUserControl ? "ControlNode" : "DecoratorNode") +
                                " may not return"));
    }
    ResetChildren(n);
    s = NodeStatus::kFailure;
  }
  return s;
}

bool Executor::ChildIndexOk(int32_t parent, int k, const char* call) {
  if (k >= 0 && k < nodes_[parent].num_children) [[likely]] return true;
  RecordError(InvalidArgumentError(Describe(parent) + ": " + call + "(" + std::to_string(k) +
                                   ") but it has " + std::to_string(nodes_[parent].num_children) +
                                   " children"));
  return false;
}

NodeStatus Executor::TickChildOf(int32_t parent, int k) {
  if (fatal_ || !ChildIndexOk(parent, k, "TickChild")) return NodeStatus::kFailure;
  const NodeStatus s = Tick(nodes_[parent].children[k]);
  current_ = parent;
  return fatal_ ? NodeStatus::kFailure : s;
}

NodeStatus Executor::ChildStatusOf(int32_t parent, int k) const {
  if (k < 0 || k >= nodes_[parent].num_children) return NodeStatus::kIdle;
  return nodes_[nodes_[parent].children[k]].status;
}

void Executor::HaltChildOf(int32_t parent, int k) {
  if (!ChildIndexOk(parent, k, "HaltChild")) return;
  HaltChild(nodes_[parent].children[k]);
  current_ = parent;
}

std::span<double> Executor::Theta(int32_t i) {
  const CompiledNode& d = ct_.nodes[i];
  if (d.an_index == 0) return {};
  const size_t m = ct_.space.actions()[d.an_index - 1].components.size();
  return std::span<double>(learn_.data() + d.learn_offset, m);
}

bool Executor::StartAction(int32_t i) {
  const CompiledNode& d = ct_.nodes[i];
  const std::span<double> theta = Theta(i);
  if (d.an_index > 0) {
    const ParameterizedAction& an = ct_.space.actions()[d.an_index - 1];
    // Built only on failure: the tick path does not allocate.
    const auto who = [&] {
      return Describe(i) + ": parameterized action " + std::to_string(an.index);
    };
    if (params_ == nullptr) {
      Fail(FailedPreconditionError(who() + " started, but the instance has no ParameterSource"));
      return false;
    }
    std::fill(theta.begin(), theta.end(), std::numeric_limits<double>::quiet_NaN());
    const Status s = params_->SelectParameters(an, theta);
    if (!s.ok()) {
      Fail(Status(s.code(), who() + ": the parameter source failed: " + s.message()));
      return false;
    }
    for (size_t k = 0; k < theta.size(); ++k) {
      const ParamComponent& c = an.components[k];
      if (!std::isfinite(theta[k])) {
        Fail(InvalidArgumentError(who() + ": component " + std::to_string(k) + " '" + c.name +
                                  "' is " + (std::isnan(theta[k]) ? "NaN" : "infinite")));
        return false;
      }
      theta[k] = std::clamp(theta[k], c.lo, c.hi);
    }
  }
  if (observer_ != nullptr) {
    const ActionInfo info{d.an_index, d.id, d.name, d.path, d.line,
                          d.an_index > 0 ? &ct_.space.actions()[d.an_index - 1] : nullptr};
    observer_->OnActionStart(info, theta);
  }
  return true;
}

void Executor::EndAction(int32_t i, NodeStatus result, bool halted) {
  const CompiledNode& d = ct_.nodes[i];
  const ActionInfo info{d.an_index, d.id, d.name, d.path, d.line,
                        d.an_index > 0 ? &ct_.space.actions()[d.an_index - 1] : nullptr};
  observer_->OnActionEnd(info, result, halted);
}

bool Executor::ReadArgs(RtNode& n, int32_t i, int* a0, int* a1) {
  *a0 = n.arg0.Get();
  *a1 = n.kind == NodeKind::kParallel ? n.arg1.Get() : 0;
  if (!n.dynamic_args) return true;  // literals were checked at load time
  if (pending_fail_) {
    pending_fail_ = false;
    return false;
  }
  const Status s = CheckBuiltinArgs(n.kind, *a0, *a1, n.num_children);
  if (!s.ok()) {
    RecordError(InvalidArgumentError(Describe(i) + ": " + s.message()));
    return false;
  }
  return true;
}

void Executor::HaltChild(int32_t i) {
  if (nodes_[i].status == NodeStatus::kRunning) HaltNode(i);
  SetStatus(nodes_[i], NodeStatus::kIdle);
}

void Executor::ResetChildren(const RtNode& n) {
  for (int32_t k = 0; k < n.num_children; ++k) HaltChild(n.children[k]);
}

void Executor::HaltNode(int32_t i) {
  RtNode& n = nodes_[i];
  current_ = i;
  switch (CategoryOf(n.kind)) {
    case NodeCategory::kCondition:
      break;
    case NodeCategory::kAction:
      if (n.kind == NodeKind::kStatefulAction && n.status == NodeStatus::kRunning) {
        static_cast<StatefulActionNode*>(n.leaf)->OnHalted();
        if (observer_ != nullptr) EndAction(i, NodeStatus::kIdle, /*halted=*/true);
      }
      break;
    case NodeCategory::kControl:
    case NodeCategory::kDecorator:
      if (n.kind == NodeKind::kTryCatch) HaltTryCatch(n, i);
      if ((n.kind == NodeKind::kUserControl || n.kind == NodeKind::kUserDecorator) &&
          n.status == NodeStatus::kRunning) {
        static_cast<ParentNode*>(n.leaf)->OnHalted();
        current_ = i;
      }
      ResetChildren(n);
      // SequenceWithMemory keeps its place when halted (BT.CPP leaves current_child_idx_).
      if (n.kind != NodeKind::kSequenceWithMemory) n.idx = 0;
      n.aux = 0;
      break;
  }
  const bool was_running = n.status == NodeStatus::kRunning;
  SetStatus(n, NodeStatus::kIdle);
  if (n.cond >= 0 && was_running) [[unlikely]] {
    const int32_t on_halted = ct_.conditions[n.cond].post[NodeConditions::kOnHalted];
    ScriptValue ignored;
    if (on_halted >= 0) RunScript(i, on_halted, &ignored);
  }
}

}  // namespace internal

// parent_node.h, through the engine.
namespace internal {

int ParentNode::child_count() const { return exec_->ChildCount(node_); }
NodeStatus ParentNode::TickChild(int k) { return exec_->TickChildOf(node_, k); }
NodeStatus ParentNode::child_status(int k) const { return exec_->ChildStatusOf(node_, k); }
void ParentNode::HaltChild(int k) { exec_->HaltChildOf(node_, k); }
void ParentNode::HaltChildren() { exec_->HaltChildrenOf(node_); }

}  // namespace internal
}  // namespace btrl::bt
