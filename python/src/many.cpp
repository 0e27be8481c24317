#include "many.hpp"

#include "input.hpp"
#include "output.hpp"

#include "roadloop/scene/report.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace roadloop::python {
namespace {

// A batch ends at this many roads per thread or this many vertices, whichever comes first:
// enough to amortise starting the threads, little enough to bound the memory.
constexpr std::size_t kRoadsPerThread = 64;
constexpr std::size_t kBatchVertices = std::size_t{1} << 22;

/// Runs work(i) for i in [0, n) on up to `threads` threads; the first exception is rethrown
/// after all have stopped.
template <class Work>
void parallelFor(std::size_t n, unsigned threads, const Work& work) {
  const std::size_t count = std::min<std::size_t>(threads, n);
  if (count <= 1) {
    for (std::size_t i = 0; i < n; ++i) work(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  const auto run = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure) failure = std::current_exception();
        next.store(n);  // the others stop at their next road
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  try {
    for (std::size_t t = 1; t < count; ++t) pool.emplace_back(run);
  } catch (...) {
    next.store(n);
    for (std::thread& thread : pool) thread.join();
    throw;
  }
  run();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

/// Converts one road, naming it in the error.
scene::Scene convert(py::handle road, std::size_t index) {
  const std::string prefix = "roads[" + std::to_string(index) + "]: ";
  try {
    return sceneFromPython(road, py::none());
  } catch (const py::type_error& e) {
    throw py::type_error(prefix + e.what());
  } catch (const py::value_error& e) {
    throw py::value_error(prefix + e.what());
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_TypeError))
      throw py::type_error(prefix + py::str(e.value()).cast<std::string>());
    if (e.matches(PyExc_ValueError))
      throw py::value_error(prefix + py::str(e.value()).cast<std::string>());
    throw;
  }
}

}  // namespace

py::list validateMany(py::handle roads, py::handle jobsArg) {
  if (!PyLong_Check(jobsArg.ptr()) || PyBool_Check(jobsArg.ptr()))
    throw py::type_error(std::string("jobs: expected an integer >= 0, got ") +
                         Py_TYPE(jobsArg.ptr())->tp_name);
  const long long jobs = PyLong_AsLongLong(jobsArg.ptr());
  if (jobs == -1 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error("jobs: " + py::str(jobsArg).cast<std::string>() + " is too large");
  }
  if (jobs < 0)
    throw py::value_error("jobs must be >= 0 (0: all cores), got " + std::to_string(jobs));
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads =
      jobs == 0 ? cores : static_cast<unsigned>(std::min<long long>(jobs, 1024));

  py::list out;
  std::vector<scene::Scene> batch;
  std::vector<scene::ValidateResult> results;
  std::size_t batchVertices = 0;
  const auto flush = [&] {
    results.assign(batch.size(), {});
    {
      py::gil_scoped_release release;
      parallelFor(batch.size(), threads,
                  [&](std::size_t i) { results[i] = scene::validateScene(batch[i]); });
    }
    for (std::size_t i = 0; i < batch.size(); ++i)
      out.append(toPython(scene::validateJson(batch[i], results[i])));
    batch.clear();
    results.clear();
    batchVertices = 0;
  };
  std::size_t index = 0;
  for (py::handle road : py::iter(roads)) {
    batch.push_back(convert(road, index++));
    batchVertices += batch.back().road.vertexCount();
    if (batch.size() >= kRoadsPerThread * threads || batchVertices >= kBatchVertices) flush();
  }
  if (!batch.empty()) flush();
  return out;
}

}  // namespace roadloop::python
