#include "services/bt/factory.hpp"

#include "services/bt/control_nodes.hpp"
#include "services/bt/decorator_nodes.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

namespace tiago::bt {
namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;

/// Element names that the format itself gives a meaning.
constexpr std::array<std::string_view, 9> kReserved = {"root",   "BehaviorTree", "TreeNodesModel",
                                                       "include", "SubTree",      "Action",
                                                       "Condition", "Control",    "Decorator"};

/// The BehaviorTree.CPP v4 element that names a node by its ID attribute.
bool is_explicit_form(std::string_view tag) {
  return tag == "Action" || tag == "Condition" || tag == "Control" || tag == "Decorator";
}

std::string join(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

std::vector<const XMLElement*> child_elements(const XMLElement& element) {
  std::vector<const XMLElement*> children;
  for (const XMLElement* c = element.FirstChildElement(); c != nullptr; c = c->NextSiblingElement())
    children.push_back(c);
  return children;
}

/// The key of "{key}"; "{=}" is the port's own name.
std::string reference_key(std::string_view value, std::string_view port) {
  std::string_view key = value.substr(1, value.size() - 2);
  if (key == "=") key = port;
  return std::string(key);
}

}  // namespace

LoadError::LoadError(std::string source, int line, const std::string& what)
    : std::runtime_error(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what),
      source_(std::move(source)),
      line_(line) {}

/// Reads one document and builds its main tree. Every error is a LoadError
/// at the line of the element it is about.
class Factory::Loader {
 public:
  Loader(const Factory& factory, std::string source, const TreeOptions& options)
      : factory_(factory), source_(std::move(source)), options_(options) {
    auto context = std::make_shared<TreeContext>();
    context->clock = options.clock;
    context_ = std::move(context);
  }

  Tree load(std::string_view xml) {
    const XMLElement& root = read_document(xml, source_);
    if (trees_.empty()) fail(root, "no <BehaviorTree> in the file");

    std::string main = options_.tree_id;
    if (main.empty()) {
      if (const char* attribute = root.Attribute("main_tree_to_execute")) {
        main = attribute;
      } else if (trees_.size() == 1) {
        main = trees_.begin()->first;
      } else {
        fail(root, "the file has several trees (" + tree_ids() + ") and <root> has no main_tree_to_execute");
      }
    }
    if (!trees_.contains(main)) fail(root, "the main tree '" + main + "' is not in the file (trees: " + tree_ids() + ")");

    auto blackboard = options_.blackboard ? options_.blackboard : std::make_shared<Blackboard>();
    return Tree(build_tree(main, blackboard), blackboard);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw LoadError(source_, line, what); }
  /// At the element's line of the file it is in (the main file or an included one).
  [[noreturn]] void fail(const XMLElement& element, const std::string& what) const {
    throw LoadError(source_of(element), element.GetLineNum(), what);
  }

  const std::string& source_of(const XMLElement& element) const {
    for (const auto& [doc, source] : docs_)
      if (doc.get() == element.GetDocument()) return source;
    return source_;
  }

  /// Parses one document (the main file or an included one, named `source`)
  /// and records its trees; returns its root element.
  const XMLElement& read_document(std::string_view xml, const std::string& source) {
    auto& [doc, name] = docs_.emplace_back(std::make_unique<tinyxml2::XMLDocument>(), source);
    if (doc->Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
      // ErrorStr() repeats the line ("... Line number=3: ..."); keep what follows.
      std::string detail = doc->ErrorStr() ? doc->ErrorStr() : "";
      if (const auto at = detail.find("Line number="); at != std::string::npos) {
        const auto colon = detail.find(": ", at);
        detail = colon == std::string::npos ? std::string() : detail.substr(colon + 2);
      }
      throw LoadError(name, doc->ErrorLineNum(),
                      std::string("malformed XML: ") + doc->ErrorName() + (detail.empty() ? "" : " (" + detail + ")"));
    }
    const XMLElement& root = *doc->RootElement();
    if (std::string_view(root.Name()) != "root")
      fail(root, "the document element is <" + std::string(root.Name()) + ">, expected <root BTCPP_format=\"4\">");
    const char* format = root.Attribute("BTCPP_format");
    if (format == nullptr) fail(root, "<root> has no BTCPP_format attribute; this loader reads BTCPP_format=\"4\"");
    if (std::string_view(format) != "4")
      fail(root, "BTCPP_format=\"" + std::string(format) + "\" is not supported; this loader reads BTCPP_format=\"4\"");

    for (const XMLElement* e : child_elements(root)) {
      const std::string_view tag = e->Name();
      if (tag == "TreeNodesModel") continue;  // for editors only
      if (tag == "include") {
        include(*e, source);
        continue;
      }
      if (tag != "BehaviorTree")
        fail(*e, "unexpected <" + std::string(tag) + "> in <root>; expected <BehaviorTree>, <include> or <TreeNodesModel>");
      const char* id = e->Attribute("ID");
      if (id == nullptr || *id == '\0') fail(*e, "<BehaviorTree> without an ID");
      if (const auto it = trees_.find(id); it != trees_.end())
        fail(*e, "a second <BehaviorTree ID=\"" + std::string(id) + "\"> (the first is at " +
                     source_of(*it->second) + ":" + std::to_string(it->second->GetLineNum()) + ")");
      const auto nodes = child_elements(*e);
      if (nodes.empty()) fail(*e, "<BehaviorTree ID=\"" + std::string(id) + "\"> is empty");
      if (nodes.size() > 1)
        fail(*nodes[1], "<BehaviorTree ID=\"" + std::string(id) + "\"> has more than one root node");
      trees_.emplace(id, e);
    }
    return root;
  }

  /// <include path="FILE"/>, as in BehaviorTree.CPP v4: the trees of FILE
  /// (relative to the including file's folder) join this document's.
  void include(const XMLElement& e, const std::string& from) {
    const char* path = e.Attribute("path");
    if (path == nullptr || *path == '\0') fail(e, "<include> without a path");
    if (child_elements(e).size() > 0) fail(e, "<include> takes no children");
    std::filesystem::path file(path);
    if (file.is_relative()) file = std::filesystem::path(from).parent_path() / file;
    const std::string name = file.lexically_normal().string();
    for (const auto& [doc, source] : docs_)
      if (source == name) fail(e, "'" + name + "' is included twice (or includes itself)");
    std::ifstream in(file);
    if (!in) fail(e, "cannot read the included file '" + name + "'");
    std::stringstream text;
    text << in.rdbuf();
    read_document(text.str(), name);
  }

  std::string tree_ids() const {
    std::vector<std::string> ids;
    for (const auto& [id, element] : trees_) ids.push_back(id);
    return join(ids);
  }

  std::unique_ptr<Node> build_tree(const std::string& id, const std::shared_ptr<Blackboard>& blackboard) {
    stack_.push_back(id);
    auto root = build_node(*trees_.at(id)->FirstChildElement(), blackboard);
    stack_.pop_back();
    return root;
  }

  std::unique_ptr<Node> build_node(const XMLElement& element, const std::shared_ptr<Blackboard>& blackboard) {
    const std::string tag = element.Name();
    if (tag == "SubTree") return build_subtree(element, blackboard);
    std::string id = tag;
    if (is_explicit_form(tag)) {
      const char* attribute = element.Attribute("ID");
      if (attribute == nullptr || *attribute == '\0') fail(element, "<" + tag + "> without an ID");
      id = attribute;
    }
    const auto type = factory_.types_.find(id);
    if (type == factory_.types_.end())
      fail(element, "unknown node type '" + id + "' (not registered with the Factory)");
    const Manifest& manifest = type->second;

    NodeConfig config;
    config.type = id;
    config.name = element.Attribute("name") ? element.Attribute("name") : id;
    config.source = source_of(element);
    config.line = element.GetLineNum();
    config.blackboard = blackboard;
    config.context = context_;
    config.ports = manifest.ports;
    for (const XMLAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string name = a->Name();
      if (name == "name" || (name == "ID" && is_explicit_form(tag))) continue;
      config.port_values.emplace(name, port_value(element, id, manifest.ports, name, a->Value()));
    }
    for (const PortInfo& port : manifest.ports)
      if (port.required() && !config.port_values.contains(port.name))
        fail(element, "'" + id + "' needs port '" + port.name + "' (" + type_name(port.type) + ")");

    std::unique_ptr<Node> node;
    try {
      node = manifest.build(std::move(config));
    } catch (const std::exception& e) {
      fail(element, "cannot make '" + id + "': " + e.what());
    }
    if (!node) fail(element, "the builder of '" + id + "' made no node");
    add_children(*node, element, blackboard);
    return node;
  }

  PortValue port_value(const XMLElement& element, const std::string& id, const PortList& ports,
                       const std::string& name, std::string_view value) const {
    if (name.starts_with('_'))
      fail(element, "attribute '" + name + "' is not supported (no scripting, pre- or post-conditions)");
    const auto port = std::find_if(ports.begin(), ports.end(), [&](const PortInfo& p) { return p.name == name; });
    if (port == ports.end()) {
      std::vector<std::string> names;
      for (const PortInfo& p : ports) names.push_back(p.name);
      fail(element, "'" + id + "' has no port '" + name + "'" +
                        (names.empty() ? " (it has no ports)" : " (its ports: " + join(names) + ")"));
    }
    PortValue result;
    if (is_blackboard_reference(value)) {
      result.key = reference_key(value, name);
      if (result.key.empty()) fail(element, "port '" + name + "' of '" + id + "': an empty {} names no key");
      return result;
    }
    if (port->direction != PortDirection::kInput)
      fail(element, "port '" + name + "' of '" + id + "' is written: it needs a blackboard {key}, not '" +
                        std::string(value) + "'");
    if (!port->from_string)
      fail(element, "port '" + name + "' of '" + id + "' is a " + type_name(port->type) +
                        ", which takes a blackboard {key}, not a literal");
    try {
      result.literal = port->from_string(value);
    } catch (const std::invalid_argument& e) {
      fail(element, "port '" + name + "' of '" + id + "': " + e.what());
    }
    return result;
  }

  void add_children(Node& node, const XMLElement& element, const std::shared_ptr<Blackboard>& blackboard) {
    const auto children = child_elements(element);
    const std::string id = node.type();
    if (auto* control = dynamic_cast<ControlNode*>(&node)) {
      if (children.empty()) fail(element, "'" + id + "' is a control node and needs at least one child");
      for (const XMLElement* c : children) control->add_child(build_node(*c, blackboard));
    } else if (auto* decorator = dynamic_cast<DecoratorNode*>(&node)) {
      if (children.size() != 1)
        fail(element, "'" + id + "' is a decorator and needs exactly one child, not " + std::to_string(children.size()));
      decorator->set_child(build_node(*children.front(), blackboard));
    } else if (!children.empty()) {
      fail(*children.front(), "'" + id + "' is a leaf (" + std::string(to_string(node.kind())) +
                                  ") and takes no children");
    }
  }

  std::unique_ptr<Node> build_subtree(const XMLElement& element, const std::shared_ptr<Blackboard>& parent) {
    const char* attribute = element.Attribute("ID");
    if (attribute == nullptr || *attribute == '\0') fail(element, "<SubTree> without an ID");
    const std::string id = attribute;
    if (!trees_.contains(id)) fail(element, "unknown SubTree ID '" + id + "' (trees in the file: " + tree_ids() + ")");
    if (std::find(stack_.begin(), stack_.end(), id) != stack_.end())
      fail(element, "SubTree '" + id + "' contains itself (" + join(stack_) + ", " + id + ")");
    if (element.FirstChildElement() != nullptr) fail(*element.FirstChildElement(), "<SubTree> takes no children");

    std::map<std::string, std::string, std::less<>> remapping;
    std::map<std::string, std::any, std::less<>> literals;
    bool autoremap = false;
    for (const XMLAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string name = a->Name();
      const std::string_view value = a->Value();
      if (name == "ID" || name == "name") continue;
      if (name == "_autoremap") {
        try {
          autoremap = FromString<bool>::convert(value);
        } catch (const std::invalid_argument& e) {
          fail(element, "_autoremap: " + std::string(e.what()));
        }
        continue;
      }
      if (name.starts_with('_')) fail(element, "attribute '" + name + "' of <SubTree> is not supported");
      if (is_blackboard_reference(value)) {
        const std::string key = reference_key(value, name);
        if (key.empty()) fail(element, "port '" + name + "' of SubTree '" + id + "': an empty {} names no key");
        remapping.emplace(name, key);
      } else {
        // Typed when read: Node::get_input converts a string entry.
        literals.emplace(name, std::string(value));
      }
    }

    NodeConfig config;
    config.type = "SubTree";
    config.name = element.Attribute("name") ? element.Attribute("name") : id;
    config.source = source_of(element);
    config.line = element.GetLineNum();
    config.blackboard = parent;
    config.context = context_;
    auto node = std::make_unique<SubTree>(std::move(config), id);
    auto blackboard = std::make_shared<Blackboard>(parent, std::move(remapping), autoremap, std::move(literals));
    node->set_child(build_tree(id, blackboard));
    return node;
  }

  const Factory& factory_;
  std::string source_;
  const TreeOptions& options_;
  std::shared_ptr<const TreeContext> context_;
  /// The main document first, then each included one, with its name.
  std::vector<std::pair<std::unique_ptr<tinyxml2::XMLDocument>, std::string>> docs_;
  std::map<std::string, const XMLElement*, std::less<>> trees_;
  std::vector<std::string> stack_;  // the trees being built, outermost first
};

Factory::Factory() {
  register_node<Sequence>("Sequence");
  register_node<Sequence>("SequenceWithMemory", true);
  register_node<ReactiveSequence>("ReactiveSequence");
  register_node<Fallback>("Fallback");
  register_node<ReactiveFallback>("ReactiveFallback");
  register_node<Parallel>("Parallel");
  register_node<Inverter>("Inverter");
  register_node<ForceSuccess>("ForceSuccess");
  register_node<ForceFailure>("ForceFailure");
  register_node<RetryUntilSuccessful>("RetryUntilSuccessful");
  register_node<Timeout>("Timeout");
  register_simple_action("AlwaysSuccess", [](Node&) { return Status::kSuccess; });
  register_simple_action("AlwaysFailure", [](Node&) { return Status::kFailure; });
}

void Factory::register_builder(std::string id, PortList ports, NodeBuilder build) {
  if (id.empty()) throw std::invalid_argument("Factory: empty node type ID");
  if (std::find(kReserved.begin(), kReserved.end(), id) != kReserved.end())
    throw std::invalid_argument("Factory: '" + id + "' is part of the XML format, not a node type ID");
  if (types_.contains(id)) throw std::invalid_argument("Factory: node type '" + id + "' is already registered");
  if (!build) throw std::invalid_argument("Factory: node type '" + id + "' has no builder");
  types_.emplace(std::move(id), Manifest{std::move(ports), std::move(build)});
}

void Factory::register_simple_action(std::string id, std::function<Status(Node&)> tick, PortList ports) {
  register_builder(std::move(id), std::move(ports), [tick = std::move(tick)](NodeConfig config) {
    return std::make_unique<SimpleAction>(std::move(config), tick);
  });
}

void Factory::register_simple_condition(std::string id, std::function<bool(Node&)> check, PortList ports) {
  register_builder(std::move(id), std::move(ports), [check = std::move(check)](NodeConfig config) {
    return std::make_unique<SimpleCondition>(std::move(config), check);
  });
}

std::vector<std::string> Factory::types() const {
  std::vector<std::string> ids;
  for (const auto& [id, manifest] : types_) ids.push_back(id);
  return ids;
}

const PortList& Factory::ports(std::string_view id) const {
  const auto it = types_.find(id);
  if (it == types_.end()) throw std::out_of_range("Factory: no node type '" + std::string(id) + "'");
  return it->second.ports;
}

Tree Factory::load_text(std::string_view xml, const TreeOptions& options, std::string source) const {
  Loader loader(*this, std::move(source), options);
  return loader.load(xml);
}

Tree Factory::load_file(const std::filesystem::path& file, const TreeOptions& options) const {
  std::ifstream in(file);
  if (!in) throw LoadError(file.string(), 0, "cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  return load_text(text.str(), options, file.string());
}

}  // namespace tiago::bt
