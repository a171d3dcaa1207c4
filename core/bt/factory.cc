#include "core/bt/factory.h"

#include <cxxabi.h>
#include <tinyxml2.h>

#include <cstdlib>

#include <fstream>
#include <sstream>

#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/tree_compiler.h"

namespace btrl::bt {
namespace internal {

std::string DemangledName(const std::type_info& type) {
  int status = 0;
  char* name = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string out = (status == 0 && name != nullptr) ? name : type.name();
  std::free(name);
  return out;
}

Status HostMismatchError(const NodeInit& init, const NodeManifest& manifest, const Host* host) {
  const std::string got =
      host == nullptr ? "the instance has no host (InstanceOptions::host is null)"
                      : "the instance's host is a " + DemangledName(typeid(*host));
  return InvalidArgumentError("node " + manifest.id + " (" + init.path() +
                              ") needs a host of type " + manifest.host_type + ", but " + got);
}

Status ConstructorError(const NodeInit& init, const char* what) {
  return InternalError("the constructor of node " + init.id() + " (" + init.path() +
                       ") threw: " + what);
}

}  // namespace internal

namespace {

bool IsValidId(std::string_view id) {
  if (id.empty()) return false;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_';
    if (!ok) return false;
  }
  return true;
}

const char* ModelTag(LeafKind kind) {
  switch (kind) {
    case LeafKind::kCondition: return "Condition";
    case LeafKind::kControl: return "Control";
    case LeafKind::kDecorator: return "Decorator";
    default: return "Action";
  }
}

}  // namespace

Status Factory::Add(NodeManifest manifest) {
  if (!IsValidId(manifest.id)) {
    return InvalidArgumentError("invalid node ID \"" + manifest.id +
                                "\": use letters, digits and '_'");
  }
  if (internal::IsReservedId(manifest.id)) {
    return AlreadyExistsError("node ID \"" + manifest.id +
                              "\" is a built-in node or an XML keyword");
  }
  if (manifests_.count(manifest.id) != 0) {
    return AlreadyExistsError("node ID \"" + manifest.id + "\" is already registered");
  }
  const Status ports = ValidatePortList(manifest.ports);
  if (!ports.ok()) return ports.WithContext("node " + manifest.id);
  std::string id = manifest.id;
  manifests_.emplace(std::move(id), std::make_shared<const NodeManifest>(std::move(manifest)));
  return Status::Ok();
}

std::shared_ptr<const NodeManifest> Factory::Find(std::string_view id) const {
  auto it = manifests_.find(id);
  return it == manifests_.end() ? nullptr : it->second;
}

std::vector<std::string> Factory::RegisteredIds() const {
  std::vector<std::string> ids;
  ids.reserve(manifests_.size());
  for (const auto& [id, m] : manifests_) ids.push_back(id);
  return ids;
}

std::string Factory::TreeNodesModelXml() const {
  tinyxml2::XMLDocument doc;
  tinyxml2::XMLElement* root = doc.NewElement("root");
  root->SetAttribute("BTCPP_format", "4");
  doc.InsertFirstChild(root);
  tinyxml2::XMLElement* model = doc.NewElement("TreeNodesModel");
  root->InsertEndChild(model);
  for (const auto& [id, m] : manifests_) {
    tinyxml2::XMLElement* node = doc.NewElement(ModelTag(m->kind));
    node->SetAttribute("ID", id.c_str());
    for (const PortInfo& p : m->ports) {
      const std::string tag = std::string(PortDirectionName(p.direction())) + "_port";
      tinyxml2::XMLElement* port = doc.NewElement(tag.c_str());
      port->SetAttribute("name", p.name().c_str());
      port->SetAttribute("type", p.type_name().c_str());
      if (p.default_text() != nullptr) {
        port->SetAttribute("default", p.default_text()->c_str());
      } else if (p.default_value() != nullptr) {
        port->SetAttribute("default", FormatPortValue(*p.default_value()).c_str());
      }
      if (!p.description().empty()) port->SetText(p.description().c_str());
      node->InsertEndChild(port);
    }
    model->InsertEndChild(node);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return std::string(printer.CStr());
}

Status Factory::RegisterBehaviorTreeFromText(std::string xml, std::string source_name) {
  BTRL_ASSIGN_OR_RETURN(std::vector<std::string> ids,
                        internal::ListBehaviorTrees(xml, source_name));
  for (const std::string& id : ids) {
    for (const std::string& known : tree_ids_) {
      if (known == id) {
        return AlreadyExistsError(source_name + ": BehaviorTree \"" + id +
                                  "\" is already registered");
      }
    }
  }
  documents_.push_back(std::make_shared<const Document>(Document{std::move(xml),
                                                                 std::move(source_name)}));
  tree_ids_.insert(tree_ids_.end(), ids.begin(), ids.end());
  return Status::Ok();
}

Status Factory::RegisterBehaviorTreeFromFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError("cannot open behavior tree file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return RegisterBehaviorTreeFromText(text.str(), path);
}

Status Factory::RegisterScriptingEnum(std::string name, int value) {
  if (!IsValidId(name) || (name.front() >= '0' && name.front() <= '9') || name == "true" ||
      name == "false") {
    return InvalidArgumentError("invalid scripting enum name \"" + name + "\"");
  }
  auto [it, inserted] = enums_.emplace(name, value);
  if (!inserted && it->second != value) {
    return AlreadyExistsError("scripting enum \"" + name + "\" is already registered as " +
                              std::to_string(it->second));
  }
  return Status::Ok();
}

}  // namespace btrl::bt
