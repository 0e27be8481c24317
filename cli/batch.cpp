// roadloop batch validate INPUT [--jobs N] (SPEC section 9): one JSON line per feature, in
// input order, from a FeatureCollection or NDJSON / GeoJSONSeq, streaming.
//
// One reader thread cuts the input into items, N workers read and validate them, and this
// thread writes the lines in input order. They share a ring of slots, one per item in
// flight: item i lives in slot i mod K, so at most K items are read but not yet written, and
// at most kFlightBytes of them (the two bound the queue and the reorder window, hence memory);
// each slot's buffers are reused by every K-th item. Items go from the reader to a worker in runs
// of up to kRunItems consecutive items, and the writer takes every finished item at its turn at
// once: each hand-off costs a lock and perhaps a wake-up, far more than validating a small road.

#include "common.hpp"

#include "roadloop/scene/feature_stream.hpp"
#include "roadloop/scene/io.hpp"
#include "roadloop/scene/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace roadloop::cli {
namespace {

using Json = nlohmann::ordered_json;

/// Seconds between progress lines, and before the first.
constexpr double kProgressSeconds = 2.0;
/// The output is written when this much is waiting (and whenever the writer has to wait).
constexpr std::size_t kOutputBytes = std::size_t{1} << 16;
/// A slot's input buffer grown past this is given back after use (a rare large feature).
constexpr std::size_t kKeepBytes = std::size_t{256} << 10;
/// The reader waits while the items read but not yet written hold more bytes than this (and
/// goes on when they are down to half): with large features the slots alone would not bound
/// memory.
constexpr std::size_t kFlightBytes = std::size_t{64} << 20;
/// A run handed to a worker ends after this many items or bytes, or where the input has no
/// more bytes buffered (so that a slow pipe's features are not held back).
constexpr std::size_t kRunItems = 32;
constexpr std::size_t kRunBytes = std::size_t{1} << 20;

/// What became of one item.
enum class Verdict { Valid, Invalid, Error };

struct Slot {
  bool done = false;  // validated, its line not yet written (under the batch's mutex)
  scene::FeatureItem item;
  std::string line;  // the output line, with its '\n'
  Verdict verdict = Verdict::Valid;
};

/// Reads and validates one item into its output line: written directly for a clean road
/// (appendCleanValidateJson), else built as JSON.
void process(Slot& slot, scene::StreamLayout layout, const std::string& name) {
  std::optional<scene::FeatureRead> read;
  std::optional<scene::ValidateResult> result;
  std::string error;
  try {
    read.emplace(scene::readFeature(slot.item, layout, name));
    if (read->scene) {
      result.emplace(scene::validateScene(*read->scene));
      slot.verdict = result->validation.valid ? Verdict::Valid : Verdict::Invalid;
    } else {
      error = std::move(read->error);
    }
  } catch (const std::bad_alloc&) {
    error = "out of memory";
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!error.empty()) slot.verdict = Verdict::Error;
  const auto idText = [&] {
    return read->id->dump(-1, ' ', false, Json::error_handler_t::replace);
  };
  if (error.empty() && result) {
    std::string& line = slot.line;
    line.assign("{\"index\":");
    line += std::to_string(slot.item.index);
    if (read->id) line.append(",\"id\":").append(idText());
    line += ',';
    if (scene::appendCleanValidateJson(line, *read->scene, *result)) {
      line += "}\n";
      return;
    }
  }
  Json line = Json::object();
  auto& members = line.get_ref<Json::object_t&>();
  members.emplace_back("index", slot.item.index);
  if (read && read->id) members.emplace_back("id", std::move(*read->id));
  if (error.empty() && result) {
    Json report = scene::validateJson(*read->scene, *result);
    for (auto& [key, value] : report.get_ref<Json::object_t&>())
      members.emplace_back(key, std::move(value));
  } else {
    members.emplace_back("error", std::move(error));
  }
  slot.line = line.dump(-1, ' ', false, Json::error_handler_t::replace);
  slot.line += '\n';
}

/// The reader, the workers and the writer, and what they share.
class Batch {
 public:
  Batch(scene::FeatureStream& stream, unsigned jobs)
      : stream_(stream),
        slots_((2 * static_cast<std::size_t>(jobs) + 2) * kRunItems),
        jobs_(jobs) {}

  /// Runs the batch to its end; the exit code.
  int run() {
    std::thread reader([this] { read(); });
    std::vector<std::thread> workers;
    for (unsigned j = 0; j < jobs_; ++j) workers.emplace_back([this] { work(); });
    int code = kDone;
    std::exception_ptr failure;
    try {
      code = write();
    } catch (...) {
      failure = std::current_exception();
      stop();
    }
    reader.join();
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    workAvailable_.notify_all();
    for (std::thread& w : workers) w.join();
    if (failure) std::rethrow_exception(failure);
    return code;
  }

 private:
  /// Items [first, first + count), read and waiting for (or in) a worker.
  struct Run {
    std::size_t first = 0, count = 0;
  };

  Slot& slot(std::size_t index) { return slots_[index % slots_.size()]; }

  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    slotFree_.notify_all();
    workAvailable_.notify_all();
    slotDone_.notify_all();
  }

  void read() {
    const std::size_t k = slots_.size();
    std::size_t index = 0;     // the next item's
    std::size_t runFirst = 0;  // the first item not yet handed on
    std::size_t runBytes = 0;
    std::size_t freeBelow = k;  // items below this have a free slot
    std::size_t flight = 0;     // bytes in flight, as last seen (handed on, not yet written)
    // Hands items [runFirst, index) to the workers.
    const auto handOn = [&] {
      if (index == runFirst) return;
      bool wake = false;
      {
        std::lock_guard lock(mutex_);
        if (runFirst == 0) layout_ = stream_.layout();
        queue_.push_back({runFirst, index - runFirst});
        flightBytes_ += runBytes;
        flight = flightBytes_;
        wake = workersWaiting_ > 0;
      }
      if (wake) workAvailable_.notify_one();
      runFirst = index;
      runBytes = 0;
    };
    try {
      for (;;) {
        if (index == freeBelow) {
          handOn();
          std::unique_lock lock(mutex_);
          readerNeeds_ = index + kRunItems;  // wait for a run's worth of slots, not one
          slotFree_.wait(lock, [&] { return stopping_ || written_ + k >= readerNeeds_; });
          readerNeeds_ = 0;
          if (stopping_) return;
          freeBelow = written_ + k;
        }
        if (flight + runBytes > kFlightBytes) {
          handOn();
          std::unique_lock lock(mutex_);
          readerWaitsForBytes_ = true;
          slotFree_.wait(lock, [&] { return stopping_ || flightBytes_ <= kFlightBytes / 2; });
          readerWaitsForBytes_ = false;
          if (stopping_) return;
          flight = flightBytes_;
        }
        scene::FeatureItem& item = slot(index).item;
        if (!stream_.next(item)) break;
        runBytes += item.text.capacity();  // what it holds, not what it uses
        ++index;
        if (index - runFirst >= kRunItems || runBytes >= kRunBytes || !stream_.buffered()) handOn();
      }
    } catch (const scene::FileError& e) {
      std::lock_guard lock(mutex_);
      inputError_ = e.what();
    } catch (const std::bad_alloc&) {
      std::lock_guard lock(mutex_);
      inputError_ = stream_.name() + ": out of memory";
    }
    handOn();  // the items before the end (or before the failure)
    {
      std::lock_guard lock(mutex_);
      total_ = index;
      readerDone_ = true;
    }
    slotDone_.notify_all();
  }

  void work() {
    for (;;) {
      Run run;
      scene::StreamLayout layout{};
      {
        std::unique_lock lock(mutex_);
        ++workersWaiting_;
        workAvailable_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        --workersWaiting_;
        if (queue_.empty()) return;  // stopping
        run = queue_.front();
        queue_.pop_front();
        layout = layout_;
      }
      for (std::size_t i = run.first; i < run.first + run.count; ++i)
        process(slot(i), layout, stream_.name());
      bool wake = false;
      {
        std::lock_guard lock(mutex_);
        for (std::size_t i = run.first; i < run.first + run.count; ++i) slot(i).done = true;
        wake = writerWaitsFor_ >= run.first && writerWaitsFor_ < run.first + run.count;
      }
      if (wake) slotDone_.notify_one();
    }
  }

  /// Writes the lines in order; the exit code.
  int write() {
    const auto start = std::chrono::steady_clock::now();
    auto lastProgress = start;
    bool progressShown = false;
    std::string out;
    out.reserve(2 * kOutputBytes);
    std::size_t next = 0, valid = 0, invalid = 0, errors = 0;
    const auto showProgress = [&](const char* when) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char text[200];
      std::snprintf(text, sizeof text,
                    "batch: %zu features%s (%zu valid, %zu invalid, %zu errors), %.1f MiB read, "
                    "%.1f s",
                    next, when, valid, invalid, errors,
                    static_cast<double>(stream_.bytesRead()) / (1 << 20), s);
      printProgress(text);
      progressShown = true;
    };
    const auto progressDue = [&] {
      return std::chrono::steady_clock::now() - lastProgress >
             std::chrono::duration<double>(kProgressSeconds);
    };
    for (;;) {
      std::size_t ready = 0;  // items from `next` on that are done
      {
        std::unique_lock lock(mutex_);
        const auto count = [&] {
          while (ready < slots_.size() && slot(next + ready).done) ++ready;
          return ready > 0 || (readerDone_ && next >= total_);
        };
        if (!count()) {
          lock.unlock();
          flush(out);  // caught up: what is written shows before the input ends
          lock.lock();
          writerWaitsFor_ = next;
          while (!count()) {
            slotDone_.wait_for(lock, std::chrono::milliseconds(500));
            if (!count() && progressDue()) {
              lock.unlock();
              showProgress("");
              lastProgress = std::chrono::steady_clock::now();
              lock.lock();
            }
          }
          writerWaitsFor_ = kNobody;
        }
        if (ready == 0) break;  // the end
      }
      std::size_t bytes = 0;
      for (std::size_t i = next; i < next + ready; ++i) {
        Slot& done = slot(i);
        bytes += done.item.text.capacity();  // as the reader counted it
        out += done.line;
        switch (done.verdict) {
          case Verdict::Valid:
            ++valid;
            break;
          case Verdict::Invalid:
            ++invalid;
            break;
          case Verdict::Error:
            ++errors;
            break;
        }
        if (done.item.text.capacity() > kKeepBytes) std::string().swap(done.item.text);
        if (out.size() >= kOutputBytes) flush(out);
      }
      next += ready;
      bool wake = false;
      {
        std::lock_guard lock(mutex_);
        for (std::size_t i = next - ready; i < next; ++i) slot(i).done = false;
        written_ = next;
        flightBytes_ -= bytes;
        wake = (readerNeeds_ > 0 && written_ + slots_.size() >= readerNeeds_) ||
               (readerWaitsForBytes_ && flightBytes_ <= kFlightBytes / 2);
      }
      if (wake) slotFree_.notify_one();
      if (progressDue()) {
        showProgress("");
        lastProgress = std::chrono::steady_clock::now();
      }
    }
    flush(out);
    if (progressShown) showProgress(" done");
    std::string inputError;
    {
      std::lock_guard lock(mutex_);
      inputError = inputError_;
    }
    if (!inputError.empty()) throw Failure(kBadInput, inputError);
    return invalid + errors > 0 ? kInvalidRoad : kDone;
  }

  static void flush(std::string& out) {
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(STDOUT_FILENO, out.data() + done, out.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw Failure(kCannotWrite, std::string("<stdout>: cannot write: ") + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
    out.clear();
  }

  scene::FeatureStream& stream_;
  std::vector<Slot> slots_;
  unsigned jobs_;

  std::mutex mutex_;
  std::condition_variable slotFree_, workAvailable_, slotDone_;
  std::deque<Run> queue_;  // runs read, waiting for a worker
  scene::StreamLayout layout_ = scene::StreamLayout::Lines;
  std::size_t written_ = 0;  // items whose lines are written: their slots are free
  // Who waits, so that nobody is woken for nothing (a wake-up costs more than a small road).
  static constexpr std::size_t kNobody = static_cast<std::size_t>(-1);
  std::size_t writerWaitsFor_ = kNobody;
  std::size_t readerNeeds_ = 0;  // while the reader waits: free slots up to this item
  std::size_t flightBytes_ = 0;  // bytes of the items handed on and not yet written
  bool readerWaitsForBytes_ = false;
  int workersWaiting_ = 0;
  bool stopping_ = false;
  bool readerDone_ = false;
  std::size_t total_ = 0;
  std::string inputError_;
};

}  // namespace

Command addBatch(CLI::App& app) {
  struct Args {
    std::string input;
    unsigned jobs = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("batch", "Validate many roads in one run (JSON Lines out)");
  sub->require_subcommand(1);
  CLI::App* validate = sub->add_subcommand(
      "validate", "Validate every road of a FeatureCollection or an NDJSON / GeoJSONSeq file");
  validate->footer(
      "Output: one JSON line per feature on stdout, in input order, as soon as it is known:\n"
      "  {\"index\": i, \"id\": (when the feature has one), ...the keys of validate --json}\n"
      "  {\"index\": i, \"error\": \"FILE:LINE:COL: PATH: what\"} for a feature that is not a\n"
      "  Polygon or cannot be read; the batch goes on.\n"
      "Exit: 0 all valid, 1 any invalid or error, 2 the input as a whole is unreadable.\n"
      "Memory grows with --jobs and the largest feature, not with the number of features.");
  validate
      ->add_option("INPUT", args->input,
                   "a FeatureCollection, or one GeoJSON Feature or geometry per line (RFC 8142 "
                   "record separators accepted); - for stdin")
      ->required();
  validate->add_option("--jobs", args->jobs, "worker threads, >= 1 (default: all cores)")
      ->check(CLI::Range(1u, 4096u));
  return [args]() {
    const unsigned jobs =
        args->jobs > 0 ? args->jobs : std::max(1u, std::thread::hardware_concurrency());
    std::optional<scene::FeatureStream> stream;
    try {
      stream.emplace(args->input);
    } catch (const scene::FileError& e) {
      throw Failure(kBadInput, e.what());
    }
    return Batch(*stream, jobs).run();
  };
}

}  // namespace roadloop::cli
