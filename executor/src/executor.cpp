#include "exabot/executor/executor.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>

#include "parameter_server.hpp"
#include "runtime.hpp"

namespace exabot {

namespace fs = std::filesystem;

struct Executor::Loaded {
  ComponentSpec spec;
  std::unique_ptr<detail::ComponentNode> node;
  std::unique_ptr<Context> context;
  std::unique_ptr<Component> component;
  // Its parameters over the ROS 2 parameter services (parameter_server.hpp).
  std::unique_ptr<detail::ParameterServer> parameters;
};

namespace {
std::atomic<Executor*> g_signal_target{nullptr};

std::string find_library(const ComponentSpec& c, const std::string& base_dir) {
  std::string where = "component '" + c.name + "'";
  if (c.library.find('/') != std::string::npos) {
    fs::path p(c.library);
    if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
    if (!fs::exists(p)) throw LoadError(where, "library file '" + p.string() + "' does not exist");
    return p.string();
  }
  std::string file = c.library.rfind("lib", 0) == 0 && c.library.size() > 3 &&
                             c.library.find(".so") != std::string::npos
                         ? c.library
                         : "lib" + c.library + ".so";
  std::string searched;
  for (const auto& dir : component_search_path()) {
    fs::path p = fs::path(dir) / file;
    if (fs::exists(p)) return p.string();
    searched += (searched.empty() ? "" : ", ") + dir;
  }
  throw LoadError(where, "library '" + c.library + "' not found (looked for " + file + " in: " + searched +
                             "; set EXABOT_COMPONENT_PATH)");
}
}  // namespace

Executor::Executor(CompositionSpec spec) : spec_(std::move(spec)) {}

Executor::~Executor() {
  shutdown();
  Executor* self = this;
  g_signal_target.compare_exchange_strong(self, nullptr);
}

void Executor::load() {
  runtime_ = std::make_unique<detail::Runtime>(spec_.options);
  const Logger logger("exabot_executor");
  for (const auto& n : spec_.notes) logger.info(n);
  for (const auto& c : spec_.components) {
    std::string where = "component '" + c.name + "'";
    // "builtin": the class is linked into this program (tests, tools); nothing to load.
    if (c.library != "builtin") {
      std::string path = find_library(c, spec_.base_dir);
      if (dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
        throw LoadError(where, std::string("cannot load library: ") + dlerror());
      }
    }
    const detail::ComponentFactory* factory = detail::find_component(c.class_name);
    if (factory == nullptr) {
      std::string known;
      for (auto& k : detail::registered_components()) known += (known.empty() ? "" : ", ") + k;
      throw LoadError(where, "unknown class '" + c.class_name + "' (registered: " + (known.empty() ? "none" : known) + ")");
    }
    auto loaded = std::make_unique<Loaded>();
    loaded->spec = c;
    loaded->node = std::make_unique<detail::ComponentNode>(*runtime_, c.name, c.ns, YAML::Clone(c.parameters),
                                                           c.remappings, c.qos);
    loaded->node->param_origins = c.origins;
    loaded->context = std::make_unique<Context>(*loaded->node);
    try {
      loaded->component = (*factory)(*loaded->context);
    } catch (const RuntimeError&) {
      throw;
    } catch (const std::exception& e) {
      throw ComponentError(where, std::string("construction failed: ") + e.what());
    }
    for (auto it = loaded->node->given_params.begin(); it != loaded->node->given_params.end(); ++it) {
      std::string key = it->first.as<std::string>();
      if (loaded->node->consumed_params.count(key) == 0) {
        std::string declared;
        for (auto& d : loaded->node->declarations) declared += (declared.empty() ? "" : ", ") + d.name;
        const auto origin = c.origins.find(key);
        const std::string from =
            origin != c.origins.end() && origin->second.profile ? " in profile " + origin->second.source : "";
        throw ParameterError(c.name, key, "unknown parameter" + from + " (declared: " + (declared.empty() ? "none" : declared) + ")");
      }
    }
    loaded->parameters = std::make_unique<detail::ParameterServer>(*loaded->context, *loaded->node);
    loaded_.push_back(std::move(loaded));
  }
  runtime_->start_sim_clock();
}

void Executor::start() {
  if (!runtime_) load();
  for (auto& l : loaded_) {
    try {
      l->component->start();
    } catch (const RuntimeError&) {
      throw;
    } catch (const std::exception& e) {
      throw ComponentError("component '" + l->spec.name + "'", std::string("start failed: ") + e.what());
    }
  }
  std::vector<detail::ComponentNode*> nodes;
  for (auto& l : loaded_) nodes.push_back(l->node.get());
  runtime_->announce_graph(nodes);
  for (auto& l : loaded_) l->parameters->announce_declarations();
  runtime_->dispatcher().start();
  runtime_->timers().start();
  started_ = true;
  Executor* expected = nullptr;
  g_signal_target.compare_exchange_strong(expected, this);
}

int Executor::spin() {
  if (!started_) start();
  return runtime_->wait_for_shutdown();
}

void Executor::request_shutdown(const std::string& reason, int exit_code) {
  if (runtime_) runtime_->request_shutdown(reason, exit_code);
}

bool Executor::failed() const { return failed_ || (runtime_ && runtime_->failed()); }

void Executor::shutdown() {
  if (shut_down_ || !runtime_) return;
  shut_down_ = true;
  runtime_->timers().stop();
  runtime_->dispatcher().stop();
  for (auto it = loaded_.rbegin(); it != loaded_.rend(); ++it) {
    if (!started_) break;
    try {
      (*it)->component->stop();
    } catch (const std::exception& e) {
      (*it)->node->logger.error(std::string("stop() threw: ") + e.what());
    }
  }
  for (auto it = loaded_.rbegin(); it != loaded_.rend(); ++it) {
    (*it)->parameters.reset();  // its handlers call into the component
    (*it)->component.reset();
    runtime_->close_entities(*(*it)->node);
  }
  loaded_.clear();
  failed_ = runtime_->failed();
  runtime_.reset();
}

std::vector<std::pair<std::string, std::vector<ParamDeclaration>>> Executor::parameters() const {
  std::vector<std::pair<std::string, std::vector<ParamDeclaration>>> out;
  for (auto& l : loaded_) out.emplace_back(l->spec.name, l->node->declarations);
  return out;
}

Component* Executor::component(const std::string& name) const {
  for (auto& l : loaded_)
    if (l->spec.name == name) return l->component.get();
  return nullptr;
}

void Executor::install_signal_handlers() {
  // Block the signals in every thread (call before any thread starts) and wait for them in one
  // thread of our own, where it is safe to take locks.
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int count = 0;
      while (true) {
        int sig = 0;
        if (sigwait(&set, &sig) != 0) continue;
        if (++count > 1) _exit(128 + sig);  // second signal: the user insists
        Executor* e = g_signal_target.load();
        if (e != nullptr) {
          e->request_shutdown(sig == SIGINT ? "SIGINT" : "SIGTERM", 0);
        } else {
          _exit(128 + sig);
        }
      }
    }).detach();
  });
}

}  // namespace exabot
