// Python plugin classes registered under ids ("py/..."), and this extension as the plugin library that registers them.
//
// A PluginEntry holds plain function pointers (schema(), create(context)) with no room for the class they stand for,
// so each registered class takes one of kSlots slots, each with its own pair of functions. The extension exports
// the two symbols of a plugin library (rmpkit_plugin_abi_version, rmpkit_plugin_manifest): a registry that loads it
// (rmpkit.load() does, and rmpkit.study() through RMPKIT_PLUGIN_PATH) sees the classes registered so far. Each
// registration publishes a new manifest and keeps the old ones, whose entries registries made before still point to.
#include <dlfcn.h>

#include <array>
#include <deque>
#include <mutex>
#include <set>
#include <utility>

#include "bindings.hpp"
#include "python_plugins.hpp"
#include "rmpkit/errors.hpp"

namespace rmpkit::python {
namespace {

constexpr int kSlots = 64;

struct PythonPluginType {
  std::string id, description;
  PluginKind kind = PluginKind::LeafPolicy;
  ParamSchema schema;
  std::shared_ptr<PyRef> cls;
  bool takes_context = false;
};

std::mutex g_mutex;  // guards the table and the manifests (registries may read them from study threads)

std::array<std::unique_ptr<PythonPluginType>, kSlots>& table() {
  static auto* slots = new std::array<std::unique_ptr<PythonPluginType>, kSlots>();  // never destroyed: see PyRef
  return *slots;
}

std::deque<PluginManifest>& manifests() {
  static auto* all = new std::deque<PluginManifest>(1);  // the first one is empty
  return *all;
}

std::atomic<const PluginManifest*> g_manifest{nullptr};

ParamSchema schemaOf(int slot) {
  std::lock_guard<std::mutex> lock(g_mutex);
  return table()[static_cast<std::size_t>(slot)]->schema;
}

[[noreturn]] void throwTranslated(py::error_already_set& error, const std::string& id, const std::string& cls) {
  const py::object parameter_error = py::module_::import("rmpkit._errors").attr("ParameterError");
  if (error.matches(parameter_error)) {
    const py::object value = error.value();
    throw ParameterError(py::str(value.attr("parameter")), py::str(value.attr("message")),
                         py::str(value.attr("note")), value.attr("index").cast<int>());
  }
  throw Error(cls + "(...) of " + id + " raised " + error.what());
}

py::object contextToPython(const PluginContext& context) {
  py::dict d;
  d["node_path"] = context.node_path;
  d["seed"] = context.seed;
  d["parent_dim"] = context.parent.velocity_dim;
  d["parent_position_dim"] = context.parent.position_dim;
  d["parent_is_root"] = context.parent.is_root;
  d["robot"] = context.robot ? py::cast(std::const_pointer_cast<RobotModel>(context.robot)) : py::none();
  return py::module_::import("types").attr("SimpleNamespace")(**d);
}

Plugin* createFrom(int slot, const PluginContext& context) {
  py::gil_scoped_acquire gil;
  std::shared_ptr<PyRef> cls;
  PythonPluginType type;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    const PythonPluginType& registered = *table()[static_cast<std::size_t>(slot)];
    cls = registered.cls;
    type.id = registered.id;
    type.kind = registered.kind;
    type.takes_context = registered.takes_context;
  }
  py::dict kwargs = parametersToPython(context.params);
  if (type.takes_context) kwargs["context"] = contextToPython(context);
  py::object instance;
  try {
    instance = cls->get()(**kwargs);
  } catch (py::error_already_set& error) {
    throwTranslated(error, type.id, pythonClassName(cls->get()));
  }
  const std::string label = context.node_path + " (" + type.id + ")";
  if (type.kind == PluginKind::LeafPolicy) return static_cast<LeafPolicy*>(new PythonLeaf(instance, label));
  return static_cast<TaskMap*>(new PythonMap(instance, label));
}

template <int I>
ParamSchema slotSchema() {
  return schemaOf(I);
}
template <int I>
Plugin* slotCreate(const PluginContext& context) {
  return createFrom(I, context);
}

template <std::size_t... I>
std::array<std::pair<ParamSchema (*)(), PluginFactory>, kSlots> slotFunctions(std::index_sequence<I...>) {
  return {std::make_pair(&slotSchema<static_cast<int>(I)>, &slotCreate<static_cast<int>(I)>)...};
}

const std::array<std::pair<ParamSchema (*)(), PluginFactory>, kSlots>& functions() {
  static const auto all = slotFunctions(std::make_index_sequence<kSlots>{});
  return all;
}

/// A new manifest with every registered class (called with g_mutex held).
void publish() {
  PluginManifest manifest;
  for (int i = 0; i < kSlots; ++i)
    if (const auto& type = table()[static_cast<std::size_t>(i)])
      manifest.entries.push_back(PluginEntry{type->kind, type->id, type->description, functions()[i].first,
                                             functions()[i].second});
  manifests().push_back(std::move(manifest));
  g_manifest = &manifests().back();
}

}  // namespace
}  // namespace rmpkit::python

extern "C" __attribute__((visibility("default"))) int rmpkit_plugin_abi_version() { return rmpkit::kPluginAbiVersion; }

extern "C" __attribute__((visibility("default"))) const rmpkit::PluginManifest* rmpkit_plugin_manifest() {
  std::lock_guard<std::mutex> lock(rmpkit::python::g_mutex);
  const rmpkit::PluginManifest* current = rmpkit::python::g_manifest;
  return current ? current : &rmpkit::python::manifests().front();
}

namespace rmpkit::python {
namespace {

ParamSchema schemaFromPython(py::handle cls, const std::string& id);

PluginKind kindOf(py::handle cls, const std::string& id) {
  const py::module_ plugins = py::module_::import("rmpkit.plugins");
  if (!PyType_Check(cls.ptr()))
    throw py::type_error("register_plugin('" + id + "', ...): expected a class, got an instance of " +
                         pythonClassName(cls));
  if (PyObject_IsSubclass(cls.ptr(), plugins.attr("LeafPolicy").ptr()) == 1) return PluginKind::LeafPolicy;
  if (PyObject_IsSubclass(cls.ptr(), plugins.attr("TaskMap").ptr()) == 1) return PluginKind::TaskMap;
  throw py::type_error("register_plugin('" + id + "', ...): " + std::string(py::str(cls.attr("__qualname__"))) +
                       " derives from neither rmpkit.LeafPolicy nor rmpkit.TaskMap");
}

}  // namespace

void registerPythonPlugin(const std::string& id, py::handle cls, const std::string& description) {
  if (id.rfind("py/", 0) != 0 || id.size() <= 3 || id.find_first_of(" \t\n") != std::string::npos)
    throw py::value_error("register_plugin: a Python plugin's id starts with 'py/' and has no spaces "
                          "(e.g. 'py/my_leaf'), got '" + id + "'");
  auto type = std::make_unique<PythonPluginType>();
  type->id = id;
  type->kind = kindOf(cls, id);
  type->schema = schemaFromPython(cls, id);
  type->description = description;
  type->cls = std::make_shared<PyRef>(py::reinterpret_borrow<py::object>(cls));
  const py::object signature = py::module_::import("inspect").attr("signature")(cls);
  type->takes_context = signature.attr("parameters").contains("context");
  std::lock_guard<std::mutex> lock(g_mutex);
  int free_slot = -1;
  for (int i = 0; i < kSlots; ++i) {
    auto& slot = table()[static_cast<std::size_t>(i)];
    if (slot && slot->id == id) {  // registered again (a notebook cell run twice): the new class replaces the old
      slot = std::move(type);
      publish();
      return;
    }
    if (!slot && free_slot < 0) free_slot = i;
  }
  if (free_slot < 0)
    throw py::value_error("register_plugin: at most " + std::to_string(kSlots) + " Python plugins per process");
  table()[static_cast<std::size_t>(free_slot)] = std::move(type);
  publish();
}

const PluginEntry* findPythonPlugin(const std::string& id) {
  const PluginManifest* manifest = rmpkit_plugin_manifest();
  for (const auto& entry : manifest->entries)
    if (entry.id == id) return &entry;
  return nullptr;
}

std::vector<PluginEntry> pythonPluginEntries() { return rmpkit_plugin_manifest()->entries; }

std::string extensionPath() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&rmpkit_plugin_manifest), &info) == 0 || info.dli_fname == nullptr)
    throw Error("error: cannot find the file of the rmpkit extension module (dladdr failed)");
  return info.dli_fname;
}

/// A plugin library of the default folders that failed to load, as a Python RuntimeWarning (each once per process).
void warnLoadProblems(const PluginRegistry& registry) {
  static std::set<std::string> warned;
  for (const auto& problem : registry.loadProblems())
    if (warned.insert(problem).second) {
      const std::string text = "skipped a plugin library that does not load: " + problem;
      if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) != 0) throw py::error_already_set();
    }
}

std::shared_ptr<PluginRegistry> sharedRegistry() {
  static std::shared_ptr<PluginRegistry> registry;  // made under the GIL, kept to the end of the process
  if (!registry) {
    auto made = std::make_shared<PluginRegistry>();
    made->loadDefaults();
    warnLoadProblems(*made);
    registry = made;
  }
  return registry;
}

std::shared_ptr<PluginRegistry> freshRegistry() {
  auto registry = std::make_shared<PluginRegistry>();
  registry->loadDefaults();
  warnLoadProblems(*registry);
  registry->loadLibrary(extensionPath(), PluginSearchEntry::Origin::Program);  // not the user's plugins: list
  return registry;
}

namespace {

ParamSpec& declare(ParamSchema& schema, const std::string& type, const std::string& name, const std::string& text,
                   const std::string& unit, py::handle param, const std::string& id) {
  if (type == "number") return schema.number(name, text, unit);
  if (type == "integer") return schema.integer(name, text, unit);
  if (type == "bool") return schema.boolean(name, text);
  if (type == "string") return schema.string(name, text);
  if (type == "path") return schema.path(name, text);
  if (type == "list") return schema.list(name, text);
  if (type == "vector") return schema.vector(name, param.attr("size").cast<int>(), text, unit);
  if (type == "enum") return schema.enumeration(name, param.attr("choices").cast<std::vector<std::string>>(), text);
  throw py::value_error("register_plugin('" + id + "', ...): parameter '" + name + "' has type '" + type +
                        "'; expected number, integer, bool, string, vector, enum, path or list");
}

ParamValue defaultValue(ParamType type, py::handle value) {
  switch (type) {
    case ParamType::Number: return value.cast<double>();
    case ParamType::Integer: return value.cast<long long>();
    case ParamType::Bool: return value.cast<bool>();
    case ParamType::Vector: {
      const Eigen::VectorXd v = toVector(value, "register_plugin", "a vector default");
      return std::vector<double>(v.data(), v.data() + v.size());
    }
    case ParamType::List: return value.cast<std::vector<std::string>>();
    default: return value.cast<std::string>();
  }
}

ParamSchema schemaFromPython(py::handle cls, const std::string& id) {
  ParamSchema schema;
  const py::object parameters = py::getattr(cls, "parameters", py::list());
  const py::object param_class = py::module_::import("rmpkit.plugins").attr("Param");
  for (const py::handle param : parameters) {
    if (!py::isinstance(param, param_class))
      throw py::type_error("register_plugin('" + id + "', ...): " + std::string(py::str(cls.attr("__qualname__"))) +
                           ".parameters must hold rmpkit.Param objects, got " + pythonClassName(param));
    const auto name = param.attr("name").cast<std::string>();
    ParamSpec& spec = declare(schema, param.attr("type").cast<std::string>(), name,
                              param.attr("description").cast<std::string>(), param.attr("unit").cast<std::string>(),
                              param, id);
    if (param.attr("required").cast<bool>()) spec.required();
    const py::object value = param.attr("default");
    if (!value.is_none()) spec.defaultsTo(defaultValue(spec.type(), value));
    if (!param.attr("min").is_none()) spec.min(param.attr("min").cast<double>(), param.attr("min_exclusive").cast<bool>());
    if (!param.attr("max").is_none()) spec.max(param.attr("max").cast<double>(), param.attr("max_exclusive").cast<bool>());
  }
  const std::vector<std::string> problems = schema.checkDefaults();
  if (!problems.empty()) {
    std::string text;
    for (const auto& line : problems) text += "\n  " + line;
    throw py::value_error("register_plugin('" + id + "', ...): defaults that fail their own checks:" + text);
  }
  return schema;
}

}  // namespace
}  // namespace rmpkit::python
