#include "core/bt/export.h"

#include <tinyxml2.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/bt/internal/text.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using tinyxml2::XMLElement;

bool IsLearn(std::string_view value) {
  std::string_view t = internal::Trim(value);
  if (t.substr(0, 5) != "learn") return false;
  t = internal::Trim(t.substr(5));
  return !t.empty() && t.front() == '(';
}

class Exporter {
 public:
  Exporter(const Tree& tree, const ExportOptions& options) : tree_(tree), options_(options) {}

  Status Run(tinyxml2::XMLDocument* doc) {
    XMLElement* root = doc->RootElement();
    int anonymous = 0;
    for (XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      const std::string_view tag = e->Name();
      if (tag == "include") {
        return InvalidArgumentError("btrl export: the document uses <include>; export the "
                                    "included file on its own");
      }
      if (tag == "TreeNodesModel") {
        CollectLearnableEntries(e);
        continue;
      }
      if (tag != "BehaviorTree") continue;
      const char* id = e->Attribute("ID");
      trees_[id != nullptr ? id : "BehaviorTree_" + std::to_string(anonymous++)] = e;
    }
    auto main = trees_.find(tree_.main_tree_id());
    if (main == trees_.end()) return InvalidArgumentError("btrl export: no main tree");
    BTRL_RETURN_IF_ERROR(Walk(main->second->FirstChildElement(), main->first));
    if (next_action_ != tree_.parameter_space().size()) {
      return InternalError("btrl export: found " + std::to_string(next_action_) +
                           " parameterized actions, the tree has " +
                           std::to_string(tree_.parameter_space().size()));
    }
    if (options_.theta.empty()) {
      WriteModel(doc);
      // BT.CPP refuses a <SubTree> that does not remap a port its model declares without a
      // default; a SubTree's learnable entries default to the root entry the policy node writes.
      for (XMLElement* port : learnable_ports_) {
        const char* sub = port->Parent()->ToElement()->Attribute("ID");
        if (port->Attribute("default") == nullptr && sub != nullptr &&
            sub != tree_.main_tree_id()) {
          port->SetAttribute("default", ("{@" + std::string(port->Attribute("name")) + "}").c_str());
        }
      }
    } else {
      for (tinyxml2::XMLElement* port : learnable_ports_) port->Parent()->DeleteChild(port);
    }
    return Status::Ok();
  }

 private:
  Status Walk(XMLElement* e, const std::string& tree_id) {
    for (; e != nullptr; e = e->NextSiblingElement()) {
      const std::string_view tag = e->Name();
      if (tag == "SubTree") {
        const char* id = e->Attribute("ID");
        auto sub = id != nullptr ? trees_.find(id) : trees_.end();
        if (sub == trees_.end()) continue;
        if (auto seen = actions_in_.find(sub->first); seen != actions_in_.end()) {
          // Already rewritten; its learnable ports would need one value per use.
          if (seen->second > 0) {
            return InvalidArgumentError("btrl export: SubTree \"" + sub->first +
                                        "\" has learnable ports and is used more than once");
          }
          continue;
        }
        const int before = next_action_;
        BTRL_RETURN_IF_ERROR(Walk(sub->second->FirstChildElement(), sub->first));
        actions_in_[sub->first] = next_action_ - before;
        continue;
      }
      BTRL_RETURN_IF_ERROR(Rewrite(e, tree_id));
      BTRL_RETURN_IF_ERROR(Walk(e->FirstChildElement(), tree_id));
    }
    return Status::Ok();
  }

  // <SubTree ID="T"><input_port name="theta_1_dx">learn(lo, hi)</input_port>: learnable entries.
  void CollectLearnableEntries(XMLElement* models) {
    for (XMLElement* m = models->FirstChildElement("SubTree"); m != nullptr;
         m = m->NextSiblingElement("SubTree")) {
      const char* id = m->Attribute("ID");
      if (id == nullptr) continue;
      for (XMLElement* p = m->FirstChildElement(); p != nullptr; p = p->NextSiblingElement()) {
        const char* name = p->Attribute("name");
        const char* text = p->GetText();
        if (name == nullptr || text == nullptr || !IsLearn(text)) continue;
        entries_[id].insert(name);
        learnable_ports_.push_back(p);
      }
    }
  }

  // True when `value` reads a learnable entry of tree `tree_id`.
  bool IsLearnableEntry(const std::string& tree_id, std::string_view value) const {
    const std::string_view t = internal::Trim(value);
    if (t.size() < 3 || t.front() != '{' || t.back() != '}') return false;
    auto it = entries_.find(tree_id);
    return it != entries_.end() &&
           it->second.count(std::string(internal::Trim(t.substr(1, t.size() - 2)))) != 0;
  }

  // The compiler numbers the parameterized actions in this same pre-order.
  Status Rewrite(XMLElement* e, const std::string& tree_id) {
    bool learns = false;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      learns = learns || IsLearn(a->Value()) || IsLearnableEntry(tree_id, a->Value());
    }
    if (!learns) return Status::Ok();
    const auto& actions = tree_.parameter_space().actions();
    if (next_action_ >= static_cast<int>(actions.size())) {
      return InternalError("btrl export: more learn() ports than parameterized actions");
    }
    const ParameterizedAction& an = actions[next_action_];
    int offset = 0;
    for (int k = 0; k < next_action_; ++k) offset += static_cast<int>(actions[k].components.size());
    ++next_action_;
    for (size_t k = 0; k < an.components.size(); ++k) {
      const ParamComponent& c = an.components[k];
      const char* value = e->Attribute(c.name.c_str());
      if (value == nullptr) continue;
      const bool entry = IsLearnableEntry(tree_id, value);
      if (!entry && !IsLearn(value)) continue;
      if (!options_.theta.empty()) {
        const double v = std::clamp(options_.theta[offset + k], c.lo, c.hi);
        e->SetAttribute(c.name.c_str(), FormatPortValue(PortValue(v)).c_str());
      } else if (!entry) {
        const std::string key = "theta_" + std::to_string(an.index) + "_" + c.name;
        e->SetAttribute(c.name.c_str(), ("{" + key + "}").c_str());
        model_[tree_id].push_back({key, std::string(internal::Trim(value))});
      }
    }
    return Status::Ok();
  }

  void WriteModel(tinyxml2::XMLDocument* doc) {
    if (model_.empty()) return;
    XMLElement* root = doc->RootElement();
    XMLElement* models = root->FirstChildElement("TreeNodesModel");
    if (models == nullptr) {
      models = doc->NewElement("TreeNodesModel");
      root->InsertEndChild(models);
    }
    for (const auto& [tree_id, entries] : model_) {
      XMLElement* sub = doc->NewElement("SubTree");
      sub->SetAttribute("ID", tree_id.c_str());
      for (const auto& [key, bounds] : entries) {
        XMLElement* port = doc->NewElement("input_port");
        port->SetAttribute("name", key.c_str());
        port->SetAttribute("type", "double");
        if (tree_id != tree_.main_tree_id()) {
          // As above: read the root entry unless the <SubTree> remaps the port.
          port->SetAttribute("default", ("{@" + key + "}").c_str());
        }
        port->SetText(bounds.c_str());
        sub->InsertEndChild(port);
      }
      models->InsertFirstChild(sub);
    }
  }

  const Tree& tree_;
  const ExportOptions& options_;
  std::map<std::string, XMLElement*> trees_;
  std::map<std::string, std::set<std::string>> entries_;  // learnable entries by tree ID
  std::vector<XMLElement*> learnable_ports_;              // their model ports
  std::map<std::string, int> actions_in_;  // SubTree ID -> parameterized actions (first use)
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> model_;
  int next_action_ = 0;
};

}  // namespace

StatusOr<std::string> ExportForBehaviorTreeCpp(std::string_view xml, const Factory& factory,
                                               const std::string& source_name,
                                               const ExportOptions& options) {
  BTRL_ASSIGN_OR_RETURN(std::shared_ptr<const Tree> tree,
                        Tree::FromText(xml, factory, source_name, options.tree_id));
  const ParameterSpace& space = tree->parameter_space();
  if (!options.theta.empty() &&
      options.theta.size() != static_cast<size_t>(space.total_components())) {
    return InvalidArgumentError("btrl export: theta has " + std::to_string(options.theta.size()) +
                                " values, the tree has " +
                                std::to_string(space.total_components()) + " components (" +
                                [&] {
                                  std::string s;
                                  for (const std::string& n : space.ComponentNames()) {
                                    s += (s.empty() ? "" : ", ") + n;
                                  }
                                  return s;
                                }() + ")");
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    return InvalidArgumentError(source_name + ": malformed XML");  // loaded above: unreachable
  }
  Exporter exporter(*tree, options);
  BTRL_RETURN_IF_ERROR(exporter.Run(&doc));
  if (!options.tree_id.empty()) doc.RootElement()->SetAttribute("main_tree_to_execute",
                                                                options.tree_id.c_str());
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  std::string out(printer.CStr());
  // Read it back: it must load, and (entry mode) with the same parameter space.
  auto back = Tree::FromText(out, factory, source_name + " (exported)", options.tree_id);
  if (!back.ok()) return InternalError("btrl export: the exported tree does not load: " +
                                       back.status().message());
  if (options.theta.empty() && (*back)->parameter_space().ComponentNames() != space.ComponentNames()) {
    return InternalError("btrl export: the exported tree's parameter space differs");
  }
  if (!options.theta.empty() && (*back)->parameter_space().size() != 0) {
    return InternalError("btrl export: learnable ports are left in the exported tree");
  }
  return out;
}

}  // namespace btrl::bt
