// rmpkit.load, rmpkit.Configuration, rmpkit.run, rmpkit.study and rmpkit.plugins: what the CLI does, from Python.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include "controller.hpp"
#include "python_plugins.hpp"
#include "rmpkit/configuration.hpp"
#include "rmpkit/experiments/simulation.hpp"
#include "rmpkit/experiments/study.hpp"
#include "tree_bindings.hpp"

namespace rmpkit::python {
namespace {

using ConfigurationPtr = std::shared_ptr<Configuration>;

LoadOptions loadOptions(const std::vector<std::string>& overrides, std::optional<unsigned long long> seed) {
  LoadOptions options;
  options.overrides = overrides;
  options.seed = seed;
  options.registry = freshRegistry();  // the default plugins and the Python ones registered so far
  return options;
}

ConfigurationPtr load(const std::string& path, const std::vector<std::string>& overrides,
                      std::optional<unsigned long long> seed) {
  return std::make_shared<Configuration>(loadConfiguration(path, loadOptions(overrides, seed)));
}

ConfigurationPtr loadString(const std::string& text, const std::string& source_name, const std::string& base_dir,
                            const std::vector<std::string>& overrides, std::optional<unsigned long long> seed) {
  return std::make_shared<Configuration>(
      loadConfigurationFromString(text, source_name, base_dir, loadOptions(overrides, seed)));
}

/// What every Python node of the tree last raised, by path.
py::dict pythonErrors(const RmpTree& tree) {
  py::dict errors;
  for (const auto& node : tree.nodes()) {
    const PythonCallable* python = asPython(node.map ? static_cast<const Plugin*>(node.map.get()) : node.leaf.get());
    if (!python) continue;
    const std::string error = python->lastError();
    if (!error.empty()) errors[py::str(node.path)] = error;
  }
  return errors;
}

py::dict run(const std::string& path, const std::string& out, const std::vector<std::string>& overrides,
             std::optional<unsigned long long> seed) {
  const ConfigurationPtr configuration = load(path, overrides, seed);
  RunOptions options;
  options.out_dir = out;
  RunResult result;
  {
    py::gil_scoped_release release;  // Python nodes take the GIL themselves
    result = runExperiment(*configuration, options);
  }
  py::dict d;
  d["ok"] = result.ok;
  d["stop_reason"] = result.stop_reason;
  d["python_errors"] = pythonErrors(*configuration->tree);
  d["input_report"] = result.input_report;
  return d;
}

/// Makes the directory of this extension a plugin directory for the study's own registry while it lives.
class PythonPluginPath {
 public:
  PythonPluginPath() {
    const char* old = std::getenv("RMPKIT_PLUGIN_PATH");
    if (old) old_ = std::string(old);
    const std::string directory = std::filesystem::path(extensionPath()).parent_path().string();
    setenv("RMPKIT_PLUGIN_PATH", (old_ && !old_->empty() ? *old_ + ":" + directory : directory).c_str(), 1);
  }
  ~PythonPluginPath() {
    if (old_)
      setenv("RMPKIT_PLUGIN_PATH", old_->c_str(), 1);
    else
      unsetenv("RMPKIT_PLUGIN_PATH");
  }
  PythonPluginPath(const PythonPluginPath&) = delete;
  PythonPluginPath& operator=(const PythonPluginPath&) = delete;

 private:
  std::optional<std::string> old_;
};

py::list rowsOf(const StudyTable& table) {
  py::list rows;
  for (const StudyRow& row : table.rows) {
    py::dict d;
    d["run"] = row.run;
    d["method"] = row.method;
    d["robot"] = row.robot;
    for (std::size_t i = 0; i < table.axes.size() && i < row.axes.size(); ++i) d[py::str(table.axes[i])] = row.axes[i];
    d["seed"] = row.seed;
    for (std::size_t i = 0; i < table.columns.size() && i < row.values.size(); ++i)
      d[py::str(table.columns[i].name)] = row.values[i];
    rows.append(d);
  }
  return rows;
}

py::list study(const std::string& path, const std::string& out, int jobs, int seeds, int shard_index, int shard_count,
               bool progress) {
  StudySpec spec = loadStudy(path);
  if (seeds > 0) {
    spec.seeds.clear();
    for (int s = 1; s <= seeds; ++s) spec.seeds.push_back(static_cast<unsigned long long>(s));
  }
  StudyOptions options;
  options.jobs = jobs;
  options.shard_index = shard_index;
  options.shard_count = shard_count;
  options.out_dir = out;
  if (progress) options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  StudyTable table;
  {
    const PythonPluginPath plugin_path;
    py::gil_scoped_release release;
    table = runStudy(spec, options);
  }
  // The outputs of `rmpkit study`: study.csv (or the shard's), its columns.json and study.md.
  std::filesystem::create_directories(out);
  const std::string csv = shard_count == 1 ? "study.csv"
                                           : "study-shard-" + std::to_string(shard_index) + "-of-" +
                                                 std::to_string(shard_count) + ".csv";
  writeStudyCsv(out + "/" + csv, table);
  std::ofstream markdown(out + "/study.md");
  markdown << "Median [25th, 75th percentile] per method, robot and transition; times in s from the operator's "
              "turn to the task.\n\n" << studyTable(table);
  if (!markdown) throw Error(out + "/study.md: error: cannot write the study table");
  return rowsOf(table);
}

py::dict pluginInfo(const PluginEntry& entry, const ParamSchema& schema, const std::string& library,
                    const char* language) {
  py::dict d;
  d["id"] = entry.id;
  d["kind"] = pluginKindName(entry.kind);
  d["description"] = entry.description;
  d["library"] = library;
  d["language"] = language;
  py::list parameters;
  for (const auto& spec : schema.specs()) parameters.append(paramSpecToPython(spec));
  d["parameters"] = parameters;
  return d;
}

py::list plugins() {
  py::list list;
  const auto registry = sharedRegistry();
  for (const auto& id : registry->ids()) {
    const RegisteredPlugin& plugin = *registry->find(id);
    list.append(pluginInfo(*plugin.entry, plugin.schema, plugin.library_path, "C++"));
  }
  for (const auto& entry : pythonPluginEntries())
    list.append(pluginInfo(entry, entry.schema(), extensionPath(), "Python"));
  return list;
}

py::dict simulationSettings(const SimulationSettings& s) {
  py::dict d;
  d["duration"] = s.duration;
  d["dt"] = s.dt;
  d["integrator"] = s.integrator == Integrator::SemiImplicitEuler ? "semi_implicit_euler" : "explicit_euler";
  d["stop_speed"] = s.stop_speed;
  d["stop_hold"] = s.stop_hold;
  d["max_faults"] = s.max_faults;
  d["stop_after_input"] = s.stop_after_input;
  return d;
}

std::unique_ptr<PyController> controllerOf(const ConfigurationPtr& c, std::optional<double> dt) {
  const double period = dt ? finiteNumber(*dt, "Configuration.controller", "dt") : c->simulation.dt;
  return std::make_unique<PyController>(ControllerParts{c->tree, period, c->input, c->adapter,
                                                        c->input_space ? c->input_space->dim() : -1});
}

void bindConfigurationClass(py::module_& m) {
  py::class_<Configuration, ConfigurationPtr>(m, "Configuration", "A loaded configuration (rmpkit.load)")
      .def("controller", &controllerOf, py::arg("dt") = py::none(),
           "a controller of the configuration's tree, input source and adapter at dt (s; default simulation.dt); it "
           "keeps what it needs alive, the configuration may go")
      .def_readonly("file", &Configuration::config_file)
      .def_readonly("seed", &Configuration::seed)
      .def_property_readonly("robot", [](const Configuration& c) -> py::object {
        return c.robot ? py::cast(mutableRobot(c.robot)) : py::none();
      }, "the robot, or None for a plain vector-space root (a space section)")
      .def_property_readonly("tree", [](const Configuration& c) { return PyTree{c.tree, "a configuration", c.seed}; },
                             "the tree (frozen: tree.copy() gives one that can grow)")
      .def_property_readonly("q0", [](const Configuration& c) { return copyVector(c.q0); })
      .def_property_readonly("qd0", [](const Configuration& c) { return copyVector(c.qd0); })
      .def_property_readonly("simulation", [](const Configuration& c) { return simulationSettings(c.simulation); })
      .def_property_readonly("dt", [](const Configuration& c) { return c.simulation.dt; })
      .def_property_readonly("configuration_names", [](const Configuration& c) { return configurationNames(c); })
      .def_property_readonly("velocity_names", [](const Configuration& c) { return velocityNames(c); })
      .def_property_readonly("mission_nodes", [](const Configuration& c) {
        std::vector<std::string> paths;
        for (NodeId id : c.mission_nodes) paths.push_back(c.tree->node(id).path);
        return paths;
      })
      .def_property_readonly("adapter_id", [](const Configuration& c) -> py::object {
        return c.adapter ? py::cast(c.adapter_id) : py::none();
      })
      .def_property_readonly("input_id", [](const Configuration& c) -> py::object {
        return c.input ? py::cast(c.input_id) : py::none();
      })
      .def_property_readonly("input_labels", [](const Configuration& c) {
        return c.input_space ? c.input_space->labels : std::vector<std::string>{};
      })
      .def("__repr__", [](const Configuration& c) {
        return "<rmpkit.Configuration " + c.config_file + ": " + std::to_string(c.tree->nodes().size()) +
               " nodes, seed " + std::to_string(c.seed) + ">";
      });
}

}  // namespace

void bindConfiguration(py::module_& m) {
  bindConfigurationClass(m);
  m.def("_load", &load, py::arg("path"), py::arg("overrides"), py::arg("seed"));
  m.def("_load_string", &loadString, py::arg("text"), py::arg("source_name"), py::arg("base_dir"),
        py::arg("overrides"), py::arg("seed"));
  m.def("_run", &run, py::arg("path"), py::arg("out"), py::arg("overrides"), py::arg("seed"));
  m.def("_study", &study, py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("seeds"), py::arg("shard_index"),
        py::arg("shard_count"), py::arg("progress"));
  m.def("_plugins", &plugins);
}

}  // namespace rmpkit::python
