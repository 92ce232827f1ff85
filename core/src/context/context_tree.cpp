#include "selfsim/context/context_tree.hpp"

#include "context_internal.hpp"

namespace selfsim {

ContextTree::ContextTree() : registry_(std::make_shared<detail::RootRegistry>()) {}
ContextTree::~ContextTree() = default;
ContextTree::ContextTree(ContextTree&&) noexcept = default;
ContextTree& ContextTree::operator=(ContextTree&&) noexcept = default;

ContextScope ContextTree::begin_root(std::string_view name) {
  detail::validate_context_name(name, "");
  if (!registry_) registry_ = std::make_shared<detail::RootRegistry>();  // a moved-from tree starts afresh
  std::erase_if(registry_->roots, [](const std::weak_ptr<Context>& weak) { return weak.expired(); });
  for (const auto& weak : registry_->roots) {
    const auto root = weak.lock();
    if (root && root->name() == name) {
      throw ContextError("cannot open root context '" + std::string(name) + "': a root of that name is already open");
    }
  }
  std::shared_ptr<Context> root(new Context(std::string(name), nullptr, registry_));
  registry_->roots.push_back(root);
  return ContextScope(std::move(root));
}

std::vector<std::string> ContextTree::root_names() const {
  std::vector<std::string> names;
  if (!registry_) return names;
  for (const auto& weak : registry_->roots) {
    if (const auto root = weak.lock()) names.push_back(root->name());
  }
  return names;
}

std::vector<std::string> ContextTree::paths() const {
  std::vector<std::string> out;
  if (!registry_) return out;
  // Depth first, children in opening order.
  const auto visit = [&out](const auto& self, const Context& context) -> void {
    out.push_back(context.path());
    for (const auto& weak : context.children_) {
      if (const auto child = weak.lock()) self(self, *child);
    }
  };
  for (const auto& weak : registry_->roots) {
    if (const auto root = weak.lock()) visit(visit, *root);
  }
  return out;
}

std::string ContextTree::dump() const {
  std::string out;
  if (!registry_) return out;
  for (const auto& weak : registry_->roots) {
    if (const auto root = weak.lock()) root->dump_tree(out, 0);
  }
  return out;
}

}  // namespace selfsim
