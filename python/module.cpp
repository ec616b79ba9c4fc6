// The Python module `multiarm` (issue #18): scenes, plan(), check(), surveys and kinematics over
// the C++ library, numpy in and out. Docs: docs/python.md.
#include <pybind11/pybind11.h>

#include <chrono>
#include <exception>
#include <future>
#include <thread>

#include <ompl/util/Console.h>

#include "bindings.hpp"
#include "multiarm/core/error.hpp"

namespace multiarm::python {

namespace {

/// How often the calling thread asks the interpreter for pending signals while C++ works.
constexpr std::chrono::milliseconds kSignalPollPeriod{20};

template <class Json>
py::object jsonToPython(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.template get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.template get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.template get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& v : j) list.append(jsonToPython(v));
      return std::move(list);
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it) dict[py::str(it.key())] = jsonToPython(it.value());
      return std::move(dict);
    }
    default:  // binary and discarded values do not occur in multiarm's documents
      return py::none();
  }
}

}  // namespace

py::object toPython(const nlohmann::json& j) { return jsonToPython(j); }
py::object toPython(const nlohmann::ordered_json& j) { return jsonToPython(j); }

void runInterruptible(const std::function<void()>& work, const std::shared_ptr<std::atomic<bool>>& cancel) {
  std::packaged_task<void()> task(work);
  std::future<void> done = task.get_future();
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (done.wait_for(kSignalPollPeriod) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      // Python runs signal handlers only on its main thread between bytecodes: ask it here,
      // since this thread is blocked in C++. Off the main thread this returns 0 (no interrupt).
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        break;
      }
    }
    if (interrupted) {
      cancel->store(true);
      done.wait();  // the call ends at its next deadline check
    }
    worker.join();
  }
  if (interrupted) {
    try {
      done.get();
    } catch (...) {  // the handler's exception (KeyboardInterrupt) is the one to report
    }
    throw py::error_already_set();
  }
  done.get();  // rethrows the work's exception
}

}  // namespace multiarm::python

PYBIND11_MODULE(multiarm, m) {
  namespace mp = multiarm::python;
  m.doc() =
      "multiarm: collision-free, certified, time-parameterized motions for several Cartesian arms "
      "(scenes, plan, check, surveys, kinematics). Units are SI (m, rad, s). See docs/python.md.";
  // OMPL's informational messages would drown a session's output (the CLI does the same).
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  // Bad input is a ValueError with the library's one-line message (the CLI's, without its prefix).
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const multiarm::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("__version__") = MULTIARM_VERSION;
  mp::bindKinematics(m);
  mp::bindScene(m);
  mp::bindPlan(m);
  mp::bindSurvey(m);
}
