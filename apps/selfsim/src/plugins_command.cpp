// `selfsim plugins`: loads every plugin in the search path (and --load files) into a
// scratch registry and lists what each provides: component types with their parameters
// and percept kinds; --describe prints one type or percept kind, --json the same as JSON,
// --markdown a type's parameter table as the plugin READMEs carry it.
#include <iostream>
#include <memory>
#include <string>
#include <variant>

#include "commands.hpp"
#include "selfsim/perception_system/percept_factory.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::cli {

namespace {

nlohmann::json param_json(const ParamSpec& spec) {
  nlohmann::json j{{"name", spec.name}, {"type", to_string(spec.type)}, {"doc", spec.doc}};
  j["required"] = spec.is_required();
  if (spec.default_value) j["default"] = to_json(*spec.default_value);
  if (spec.min) j["min"] = *spec.min;
  if (spec.max) j["max"] = *spec.max;
  if (!spec.choices.empty()) j["choices"] = spec.choices;
  return j;
}

nlohmann::json type_json(const RegisteredType& t) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : t.info.params) params.push_back(param_json(p));
  return {
      {"type", t.info.name},     {"summary", t.info.summary},          {"stage", to_string(t.info.effective_stage())},
      {"plugin", t.plugin.name}, {"plugin_version", t.plugin.version}, {"file", t.plugin.path},
      {"params", params}};
}

nlohmann::json percept_kind_json(const RegisteredExtension& k) {
  return {{"kind", k.info.name},     {"tree_kind", k.info.short_name()},   {"summary", k.info.summary},
          {"plugin", k.plugin.name}, {"plugin_version", k.plugin.version}, {"file", k.plugin.path}};
}

// The kinds every percept tree has without a plugin, named as plugin kinds are: percept.KIND.
nlohmann::json standard_percept_kinds_json(const perception_system::PerceptFactory& standard) {
  nlohmann::json kinds = nlohmann::json::array();
  for (const auto& kind : standard.kinds()) {
    kinds.push_back({{"kind", "percept." + kind}, {"tree_kind", kind}, {"summary", standard.find(kind)->summary}});
  }
  return kinds;
}

void print_params(const RegisteredType& t) {
  if (t.info.params.empty()) {
    std::cout << "    (no parameters)\n";
    return;
  }
  for (const auto& p : t.info.params) {
    std::string line = "    " + p.name + " (" + to_string(p.type) + ")";
    line += p.is_required() ? ", required" : ", default " + to_display_string(*p.default_value);
    if (auto range = p.range_text(); !range.empty()) line += ", " + range;
    std::cout << line << "\n        " << p.doc << "\n";
  }
}

// Text for one cell of a Markdown table: no line breaks, and a '|' that does not end it.
std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string markdown_default(const RegisteredType& t, const ParamSpec& p) {
  if (p.is_required()) return "required";
  const ParamValue& value = *p.default_value;
  if (const auto* s = std::get_if<std::string>(&value)) return s->empty() ? "`\"\"`" : "`" + markdown_cell(*s) + "`";
  const nlohmann::json j = to_json(value);
  std::string text = j.dump();
  // A long list or mapping (sensor.virtual_human's imitation) would swamp the table.
  constexpr std::size_t kLongest = 60;
  if (text.size() > kLongest && (j.is_array() || j.is_object())) {
    const std::string n = std::to_string(j.size());
    return (j.is_array() ? "a list of " + n + " entries" : "a mapping of " + n + " keys") +
           " (`selfsim plugins --describe " + t.info.name + " --json`)";
  }
  return "`" + markdown_cell(text) + "`";
}

std::string markdown_range(const ParamSpec& p) {
  if (p.choices.empty()) return markdown_cell(p.range_text());
  std::string out = "one of ";
  for (std::size_t i = 0; i < p.choices.size(); ++i) out += (i ? ", `" : "`") + markdown_cell(p.choices[i]) + "`";
  return out;
}

// The type's parameters as a Markdown table, as the plugin READMEs carry it between
// `<!-- params: TYPE -->` and `<!-- /params -->` (scripts/update-plugin-docs).
std::string params_markdown(const RegisteredType& t) {
  if (t.info.params.empty()) return "`" + t.info.name + "` has no parameters.\n";
  std::string out = "| parameter | type | default | range | what it is |\n|---|---|---|---|---|\n";
  for (const auto& p : t.info.params) {
    out += "| `" + markdown_cell(p.name) + "` | " + to_string(p.type) + " | " + markdown_default(t, p) + " | " +
           markdown_range(p) + " | " + markdown_cell(p.doc) + " |\n";
  }
  return out;
}

}  // namespace

void add_plugins_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("plugins", "List the plugins found and the component types and percept kinds they provide");
  struct Options {
    std::string describe;
    bool json = false;
    bool markdown = false;
    std::vector<std::string> plugin_paths;
    std::vector<std::string> files;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("--describe", options->describe,
                  "Print one type's parameters (name, type, default, range, doc), or a percept kind's summary");
  auto* json_flag = cmd->add_flag("--json", options->json, "Print JSON instead of text");
  cmd->add_flag("--markdown", options->markdown,
                "With --describe TYPE: print the type's parameters as a Markdown table (the plugin READMEs' "
                "tables, see scripts/update-plugin-docs)")
      ->excludes(json_flag);
  cmd->add_option("--plugin-path", options->plugin_paths, "Also search DIR for plugins (repeatable)");
  cmd->add_option("--load", options->files, "Also load this plugin file (repeatable)");
  cmd->callback([options] {
    if (options->markdown && options->describe.empty()) {
      std::cerr << "--markdown prints one type's parameter table: give --describe TYPE\n";
      throw Exit{1};
    }
    Registry registry;
    PluginLoader loader(registry);
    std::vector<std::string> search = options->plugin_paths;
    for (const auto& dir : PluginLoader::default_search_path()) search.push_back(dir);
    std::vector<std::string> files = PluginLoader::discover(search);
    files.insert(files.end(), options->files.begin(), options->files.end());
    nlohmann::json rejected = nlohmann::json::array();
    for (const auto& file : files) {
      try {
        (void)loader.load(file);
      } catch (const std::exception& e) {
        rejected.push_back({{"file", file}, {"error", e.what()}});
        if (!options->json) std::cerr << "skipped: " << e.what() << "\n";
      }
    }
    const auto standard = perception_system::PerceptFactory::with_standard_kinds();
    if (!options->describe.empty()) {
      auto type = registry.find(options->describe);
      const std::string role = "percept.";
      if (options->markdown && !type) {
        std::cerr << "no plugin provides component type '" << options->describe << "'";
        if (auto near = nearest_name(options->describe, registry.type_names())) {
          std::cerr << " (did you mean '" << *near << "'?)";
        }
        std::cerr << "; --markdown prints a component type's parameter table\n";
        throw Exit{1};
      }
      if (auto kind = registry.find_extension(options->describe); !type && kind) {
        if (options->json) {
          std::cout << percept_kind_json(*kind).dump(2) << "\n";
        } else {
          std::cout << kind->info.name << " — " << kind->info.summary << "\n  " << kind->info.point
                    << (kind->info.usage.empty() ? "" : " (write " + kind->info.usage + ")") << ", from plugin "
                    << kind->plugin.name << " " << kind->plugin.version << " (" << kind->plugin.path << ")\n";
        }
        return;
      }
      if (!type && options->describe.starts_with(role) && standard.has(options->describe.substr(role.size()))) {
        const std::string tree_kind = options->describe.substr(role.size());
        const std::string& summary = standard.find(tree_kind)->summary;
        if (options->json) {
          std::cout << nlohmann::json{{"kind", options->describe},
                                      {"tree_kind", tree_kind},
                                      {"summary", summary},
                                      {"plugin", ""}}
                           .dump(2)
                    << "\n";
        } else {
          std::cout << options->describe << " — " << summary << "\n  percept kind (write 'kind: " << tree_kind
                    << "' in a percept.tree's tree), built into the core\n";
        }
        return;
      }
      if (!type) {
        std::vector<std::string> names = registry.type_names();
        for (const auto& name : registry.extension_names()) names.push_back(name);
        for (const auto& kind : standard.kinds()) names.push_back(role + kind);
        std::string sentence = "no plugin provides type or percept kind '" + options->describe + "'";
        if (auto near = nearest_name(options->describe, names)) {
          sentence += " (did you mean '" + *near + "'?)";
        }
        std::cerr << sentence << "\n";
        throw Exit{1};
      }
      if (options->markdown) {
        std::cout << params_markdown(*type);
      } else if (options->json) {
        std::cout << type_json(*type).dump(2) << "\n";
      } else {
        std::cout << type->info.name << " — " << type->info.summary << "\n  stage "
                  << to_string(type->info.effective_stage()) << ", from plugin " << type->plugin.name << " "
                  << type->plugin.version << " (" << type->plugin.path << ")\n  parameters:\n";
        print_params(*type);
      }
      return;
    }
    if (options->json) {
      nlohmann::json out{{"search_path", search},
                         {"plugins", nlohmann::json::array()},
                         {"core_percept_kinds", standard_percept_kinds_json(standard)},
                         {"rejected", rejected}};
      for (const auto& plugin : registry.plugins()) {
        nlohmann::json types = nlohmann::json::array();
        for (const auto& name : plugin.types) types.push_back(type_json(*registry.find(name)));
        nlohmann::json kinds = nlohmann::json::array();
        for (const auto& name : plugin.extensions) kinds.push_back(percept_kind_json(*registry.find_extension(name)));
        out["plugins"].push_back({{"name", plugin.name},
                                  {"version", plugin.version},
                                  {"file", plugin.path},
                                  {"compiler", plugin.compiler},
                                  {"selfsim_version", plugin.selfsim_version},
                                  {"types", types},
                                  {"percept_kinds", kinds}});
      }
      std::cout << out.dump(2) << "\n";
      return;
    }
    if (registry.plugins().empty()) {
      std::cout << "no plugins found in:";
      for (const auto& dir : search) std::cout << " " << dir;
      std::cout << "\n";
      return;
    }
    for (const auto& plugin : registry.plugins()) {
      std::cout << plugin.name << " " << plugin.version << "  (" << plugin.path << ")\n";
      for (const auto& name : plugin.types) {
        auto type = registry.find(name);
        std::cout << "  " << name << " [" << to_string(type->info.effective_stage()) << "] — " << type->info.summary
                  << "\n";
        print_params(*type);
      }
      for (const auto& name : plugin.extensions) {
        auto extension = registry.find_extension(name);
        std::cout << "  " << name << " [" << extension->info.point
                  << (extension->info.usage.empty() ? "" : ", " + extension->info.usage) << "] — "
                  << extension->info.summary << "\n";
      }
    }
    std::cout << "percept kinds built into the core:";
    for (const auto& kind : standard.kinds()) std::cout << " " << kind;
    std::cout << "\n";
  });
}

}  // namespace selfsim::cli
