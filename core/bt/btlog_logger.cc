#include "core/bt/btlog_logger.h"

#include <tinyxml2.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>

#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/compiled_tree.h"

namespace btrl::bt {
namespace {

constexpr std::string_view kMagic = "BTCPP4-FileLogger2";
constexpr uint8_t kProtocol = 1;
constexpr size_t kRecordBytes = 9;
constexpr size_t kFlushBytes = 64 * 1024;

void PutLittleEndian(std::string* out, uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) out->push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

uint64_t GetLittleEndian(std::string_view in, size_t at, int bytes) {
  uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v |= uint64_t(static_cast<uint8_t>(in[at + k])) << (8 * k);
  return v;
}

// The value a port is given in the XML, as written back.
std::string PortText(const internal::CompiledTree& ct, const internal::CompiledNode& n,
                     const internal::PortBinding& b) {
  using Kind = internal::PortBinding::Kind;
  switch (b.kind) {
    case Kind::kUnconnected: return {};
    // The value as written (an enum port's name, as BT.CPP keeps its remapping strings); a port
    // left to its default shows the default.
    case Kind::kLiteral: return b.key.empty() ? FormatPortValue(ct.literals[b.index]) : b.key;
    case Kind::kBlackboard: return b.key;
    case Kind::kLearnable: {
      const ParamComponent& c =
          ct.space.actions()[n.an_index - 1].components[b.index - n.learn_offset];
      return "learn(" + FormatPortValue(PortValue(c.lo)) + ", " + FormatPortValue(PortValue(c.hi)) +
             ")";
    }
  }
  return {};
}

constexpr const char* kPreNames[] = {"_failureIf", "_successIf", "_skipIf", "_while"};
constexpr const char* kPostNames[] = {"_onSuccess", "_onFailure", "_onHalted", "_post"};

class XmlWriter {
 public:
  explicit XmlWriter(const internal::CompiledTree& ct) : ct_(ct) {}

  std::string Write() {
    tinyxml2::XMLElement* root = doc_.NewElement("root");
    root->SetAttribute("BTCPP_format", "4");
    root->SetAttribute("main_tree_to_execute", ct_.main_tree.c_str());
    doc_.InsertFirstChild(root);
    // The main tree, then each SubTree instance in pre-order (nodes are stored in pre-order).
    AddBehaviorTree(root, ct_.main_tree, "", 0);
    for (size_t i = 0; i < ct_.nodes.size(); ++i) {
      const internal::CompiledNode& n = ct_.nodes[i];
      if (n.kind == internal::NodeKind::kSubTree && !n.children.empty()) {
        AddBehaviorTree(root, n.subtree_id, n.path, n.children.front());
      }
    }
    AddModels(root);
    tinyxml2::XMLPrinter printer;
    doc_.Print(&printer);
    return std::string(printer.CStr());
  }

 private:
  void AddBehaviorTree(tinyxml2::XMLElement* root, const std::string& id,
                       const std::string& fullpath, int32_t top) {
    tinyxml2::XMLElement* bt = doc_.NewElement("BehaviorTree");
    bt->SetAttribute("ID", id.c_str());
    bt->SetAttribute("_fullpath", fullpath.c_str());
    root->InsertEndChild(bt);
    AddNode(bt, top);
  }

  void AddNode(tinyxml2::XMLElement* parent, int32_t i) {
    const internal::CompiledNode& n = ct_.nodes[i];
    tinyxml2::XMLElement* e = doc_.NewElement(n.id.c_str());
    if (n.kind == internal::NodeKind::kSubTree) {
      e->SetAttribute("ID", n.subtree_id.c_str());
      e->SetAttribute("_fullpath", n.path.c_str());
    } else {
      e->SetAttribute("name", n.name.c_str());
    }
    e->SetAttribute("_uid", i + 1);
    for (size_t k = 0; k < n.bindings.size(); ++k) {
      if (n.bindings[k].kind == internal::PortBinding::Kind::kUnconnected) continue;
      e->SetAttribute((*n.ports)[k].name().c_str(), PortText(ct_, n, n.bindings[k]).c_str());
    }
    if (n.kind == internal::NodeKind::kScript && n.script >= 0) {
      e->SetAttribute("code", ct_.scripts[n.script].text.c_str());
    }
    if (n.conditions >= 0) {
      const internal::NodeConditions& c = ct_.conditions[n.conditions];
      for (int k = 0; k < internal::NodeConditions::kNumPre; ++k) {
        if (c.pre[k] >= 0) e->SetAttribute(kPreNames[k], ct_.scripts[c.pre[k]].text.c_str());
      }
      for (int k = 0; k < internal::NodeConditions::kNumPost; ++k) {
        if (c.post[k] >= 0) e->SetAttribute(kPostNames[k], ct_.scripts[c.post[k]].text.c_str());
      }
    }
    if (n.manifest != nullptr) models_.emplace(n.id, n.manifest.get());
    parent->InsertEndChild(e);
    if (n.kind == internal::NodeKind::kSubTree) return;  // written as its own BehaviorTree
    for (int32_t child : n.children) AddNode(e, child);
  }

  void AddModels(tinyxml2::XMLElement* root) {
    tinyxml2::XMLElement* model = doc_.NewElement("TreeNodesModel");
    root->InsertEndChild(model);
    for (const auto& [id, m] : models_) {
      const char* tag = m->kind == LeafKind::kCondition   ? "Condition"
                        : m->kind == LeafKind::kControl   ? "Control"
                        : m->kind == LeafKind::kDecorator ? "Decorator"
                                                          : "Action";
      tinyxml2::XMLElement* node = doc_.NewElement(tag);
      node->SetAttribute("ID", id.c_str());
      for (const PortInfo& p : m->ports) {
        const std::string port_tag = std::string(PortDirectionName(p.direction())) + "_port";
        tinyxml2::XMLElement* port = doc_.NewElement(port_tag.c_str());
        port->SetAttribute("name", p.name().c_str());
        port->SetAttribute("type", p.type_name().c_str());
        if (!p.description().empty()) port->SetText(p.description().c_str());
        node->InsertEndChild(port);
      }
      model->InsertEndChild(node);
    }
  }

  const internal::CompiledTree& ct_;
  tinyxml2::XMLDocument doc_;
  std::map<std::string, const NodeManifest*> models_;
};

}  // namespace

std::string ExpandedTreeXml(const Tree& tree) { return XmlWriter(tree.compiled()).Write(); }

StatusOr<std::unique_ptr<BtlogLogger>> BtlogLogger::Open(const std::string& path,
                                                         const Tree& tree,
                                                         const BtlogOptions& options) {
  constexpr std::string_view kExt = ".btlog";
  if (path.size() <= kExt.size() || path.compare(path.size() - kExt.size(), kExt.size(), kExt) != 0) {
    return InvalidArgumentError("btlog file " + path + ": the name must end in .btlog (Groot2 "
                                "opens only those)");
  }
  if (tree.node_count() > 0xffff) {
    return InvalidArgumentError("btlog file " + path + ": the tree has " +
                                std::to_string(tree.node_count()) +
                                " nodes; the format's node uids hold at most 65535");
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    return NotFoundError("cannot create btlog file " + path + ": " + std::strerror(errno));
  }
  std::unique_ptr<BtlogLogger> log(new BtlogLogger(path, f, options.clock_origin_micros));
  const std::string xml = ExpandedTreeXml(tree);
  int64_t start = options.start_unix_micros;
  if (start < 0) {
    start = std::chrono::duration_cast<std::chrono::microseconds>(
                std::chrono::system_clock::now().time_since_epoch())
                .count();
  }
  log->buffer_.append(kMagic);
  log->buffer_.push_back(static_cast<char>(kProtocol));
  PutLittleEndian(&log->buffer_, static_cast<uint32_t>(xml.size()), 4);
  log->buffer_.append(xml);
  PutLittleEndian(&log->buffer_, static_cast<uint64_t>(start), 8);
  BTRL_RETURN_IF_ERROR(log->Flush());
  return log;
}

BtlogLogger::BtlogLogger(std::string path, std::FILE* file, int64_t origin)
    : path_(std::move(path)), file_(file), origin_(origin) {}

BtlogLogger::~BtlogLogger() { (void)Close(); }

void BtlogLogger::OnStatusChange(const StatusChange& change) {
  if (file_ == nullptr) return;
  if (origin_ < 0) origin_ = change.micros;
  const int64_t t = change.micros > origin_ ? change.micros - origin_ : 0;
  PutLittleEndian(&buffer_, static_cast<uint64_t>(t) & ((uint64_t(1) << 48) - 1), 6);
  PutLittleEndian(&buffer_, static_cast<uint16_t>(change.uid), 2);
  buffer_.push_back(static_cast<char>(change.status));
  ++transitions_;
  if (buffer_.size() >= kFlushBytes) (void)Flush();
}

Status BtlogLogger::Flush() {
  if (file_ == nullptr || !error_.ok()) return error_;
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    error_ = DataLossError("cannot write btlog file " + path_ + ": " + std::strerror(errno));
  }
  buffer_.clear();
  return error_;
}

Status BtlogLogger::Close() {
  if (file_ == nullptr) return error_;
  (void)Flush();
  if (std::fclose(file_) != 0 && error_.ok()) {
    error_ = DataLossError("cannot close btlog file " + path_ + ": " + std::strerror(errno));
  }
  file_ = nullptr;
  return error_;
}

StatusOr<Btlog> ParseBtlog(std::string_view bytes) {
  const auto fail = [](size_t at, const std::string& what) {
    return DataLossError("btlog: at byte " + std::to_string(at) + ": " + what);
  };
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic) {
    return fail(0, "not a FileLogger2 file (the magic \"BTCPP4-FileLogger2\" is missing)");
  }
  size_t at = kMagic.size();
  if (bytes.size() < at + 1 + 4) return fail(at, "truncated header");
  Btlog log;
  log.protocol = static_cast<uint8_t>(bytes[at]);
  at += 1;
  const uint64_t n = GetLittleEndian(bytes, at, 4);
  at += 4;
  if (bytes.size() - at < n + 8) return fail(at, "truncated tree XML or start time");
  log.xml = std::string(bytes.substr(at, n));
  at += n;
  log.start_unix_micros = static_cast<int64_t>(GetLittleEndian(bytes, at, 8));
  at += 8;
  if ((bytes.size() - at) % kRecordBytes != 0) {
    return fail(at + (bytes.size() - at) / kRecordBytes * kRecordBytes, "a partial record");
  }
  for (; at < bytes.size(); at += kRecordBytes) {
    const uint8_t status = static_cast<uint8_t>(bytes[at + 8]);
    if (status > static_cast<uint8_t>(NodeStatus::kSkipped)) {
      return fail(at + 8, "status " + std::to_string(status) + " is not a NodeStatus");
    }
    log.transitions.push_back({static_cast<int64_t>(GetLittleEndian(bytes, at, 6)),
                               static_cast<int>(GetLittleEndian(bytes, at + 6, 2)),
                               static_cast<NodeStatus>(status)});
  }
  return log;
}

}  // namespace btrl::bt
