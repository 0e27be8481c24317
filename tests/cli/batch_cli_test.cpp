// roadloop batch validate as a process (SPEC section 9): the layouts give the same lines, each
// line is what `roadloop validate --json` says of that feature alone, order kept whatever the
// jobs, error lines and the batch going on, whole-input failures, stdin, output that starts
// before the input ends, memory that does not grow with the number of features, and GEOS
// (shapely) agreeing on the verdicts of random roads.
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using roadloop::test::Outcome;
using roadloop::test::slurp;
using roadloop::test::spit;

std::string dir() {
  static const std::string d = roadloop::test::freshDir("batch");
  return d;
}

Outcome batch(const std::vector<std::string>& args, const std::string& input = "") {
  std::vector<std::string> all{"batch", "validate"};
  all.insert(all.end(), args.begin(), args.end());
  return roadloop::test::roadloop(all, dir(), input, std::chrono::seconds(600));
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<json> parseLines(const std::string& text) {
  std::vector<json> out;
  for (const std::string& line : splitLines(text)) out.push_back(json::parse(line));
  return out;
}

using Ring = std::vector<std::pair<double, double>>;

std::string ringJson(const Ring& r) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (std::size_t i = 0; i <= r.size(); ++i)
    s << (i ? "," : "") << "[" << r[i % r.size()].first << "," << r[i % r.size()].second << "]";
  s << "]";
  return s.str();
}

std::string polygonJson(const std::vector<Ring>& rings) {
  std::string s = R"({"type":"Polygon","coordinates":[)";
  for (std::size_t k = 0; k < rings.size(); ++k) s += (k ? "," : "") + ringJson(rings[k]);
  return s + "]}";
}

std::string featureJson(const std::string& id, const std::vector<Ring>& rings,
                        const std::string& extra = "") {
  return R"({"type":"Feature",)" + (id.empty() ? "" : "\"id\":" + id + ",") +
         R"("properties":{"note":"a \"quoted\" ] } [ {"},"geometry":)" + polygonJson(rings) +
         extra + "}";
}

Ring circle(int n, double r, double cx = 0, double cy = 0) {
  Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

/// A mix: valid and invalid roads, holes, string and number ids, no id, cars.
std::vector<std::string> mixedFeatures(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> kind(0, 5), size(3, 300);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    const std::string id = i % 3 == 0   ? ""
                           : i % 3 == 1 ? std::to_string(1000 + i)
                                        : "\"road-" + std::to_string(i) + "\"";
    switch (kind(rng)) {
      case 0:  // a bow tie
        out.push_back(featureJson(id, {{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}));
        break;
      case 1:  // a ring road
        out.push_back(featureJson(id, {circle(size(rng), 100), circle(size(rng), 50)}));
        break;
      case 2:  // a hole outside
        out.push_back(featureJson(id, {circle(12, 10), circle(8, 2, 50, 50)}));
        break;
      case 3:  // a car on the road, one leaving it
        out.push_back(featureJson(
            id, {circle(40, 100)},
            R"(,"roadloop":{"cars":[{"keyframes":[{"position":[0,0]},{"position":[500,0],"duration":2}]}]})"));
        break;
      default:
        out.push_back(featureJson(id, {circle(size(rng), 1 + i)}));
    }
  }
  return out;
}

std::string asCollection(const std::vector<std::string>& features) {
  std::string s = "{\"type\": \"FeatureCollection\",\n\"features\": [\n";
  for (std::size_t i = 0; i < features.size(); ++i) s += (i ? ",\n" : "") + features[i];
  return s + "\n]\n}\n";
}

std::string asLines(const std::vector<std::string>& features, const std::string& before = "") {
  std::string s;
  for (const std::string& f : features) s += before + f + "\n";
  return s;
}

TEST(Batch, CollectionAndLinesGiveTheSameLines) {
  const std::vector<std::string> features = mixedFeatures(60, 1);
  spit(dir() + "/mixed.geojson", asCollection(features));
  spit(dir() + "/mixed.ndjson", asLines(features));
  const Outcome c = batch({"mixed.geojson"});
  const Outcome l = batch({"mixed.ndjson"});
  const Outcome r = batch({"-"}, asLines(features, "\x1E"));
  EXPECT_EQ(c.code, 1) << c.err;  // there are invalid roads
  EXPECT_TRUE(c.err.empty()) << c.err;
  EXPECT_EQ(l.code, 1);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(splitLines(c.out).size(), features.size());
  EXPECT_EQ(c.out, l.out);
  EXPECT_EQ(c.out, r.out);
  const std::vector<json> lines = parseLines(c.out);
  std::set<std::string> kinds;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["index"], i);
    if (i % 3 == 0) {
      EXPECT_FALSE(lines[i].contains("id"));
    } else if (i % 3 == 1) {
      EXPECT_EQ(lines[i]["id"], 1000 + static_cast<int>(i));
    } else {
      EXPECT_EQ(lines[i]["id"], "road-" + std::to_string(i));
    }
    kinds.insert(lines[i]["valid"].get<bool>() ? "valid" : "invalid");
    for (const json& w : lines[i]["warnings"]) kinds.insert(w["kind"].get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"valid", "invalid", "off_road"}));
}

TEST(Batch, EachLineIsWhatValidateSaysOfThatFeature) {
  const std::vector<std::string> features = mixedFeatures(12, 2);
  spit(dir() + "/each.ndjson", asLines(features));
  const Outcome b = batch({"each.ndjson", "--jobs", "2"});
  const std::vector<json> lines = parseLines(b.out);
  ASSERT_EQ(lines.size(), features.size()) << b.err;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const std::string name = "each_" + std::to_string(i) + ".geojson";
    spit(dir() + "/" + name, features[i]);
    const Outcome v = roadloop::test::roadloop({"validate", name, "--json"}, dir());
    json expected = json::parse(v.out);
    json got = lines[i];
    got.erase("index");
    got.erase("id");
    EXPECT_EQ(got, expected) << "feature " << i;
  }
}

TEST(Batch, OrderIsKeptWithOneJobAndWithFour) {
  // Large and small roads interleaved, so workers finish out of order; more features than
  // the batch holds in flight with any of these job counts (it hands them on in runs, which
  // the large ones cut short by their bytes), so the slots are reused many times.
  std::vector<std::string> features;
  for (int i = 0; i < 1000; ++i)
    features.push_back(featureJson(std::to_string(i), {circle(i % 7 == 0 ? 12000 : 5, 10 + i)}));
  spit(dir() + "/order.ndjson", asLines(features));
  const Outcome one = batch({"order.ndjson", "--jobs", "1"});
  const Outcome two = batch({"order.ndjson", "--jobs", "2"});
  const Outcome four = batch({"order.ndjson", "--jobs", "4"});
  EXPECT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(two.out, one.out);
  EXPECT_EQ(four.code, 0) << four.err;
  EXPECT_EQ(one.out, four.out);
  const std::vector<json> lines = parseLines(four.out);
  ASSERT_EQ(lines.size(), features.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["index"], i);
    EXPECT_EQ(lines[i]["id"], i);
    EXPECT_EQ(lines[i]["vertices"], i % 7 == 0 ? 12000 : 5);
  }
}

TEST(Batch, FeaturesThatAreNoPolygonGiveErrorLinesAndTheBatchGoesOn) {
  const std::string good = featureJson("\"g\"", {circle(5, 1)});
  const std::vector<std::string> input = {
      good,
      R"({"type":"Feature","id":"mp","geometry":{"type":"MultiPolygon","coordinates":[[[[0,0],[1,0],[1,1],[0,0]]]]}})",
      R"({"type":"Feature","id":7,"geometry":{"type":"LineString","coordinates":[[0,0],[1,1]]}})",
      R"({"type":"Point","coordinates":[0,0]})",
      R"({"type":"Feature","geometry":null})",
      good.substr(0, good.size() / 2),  // a broken line
      "[1, 2]",
      good};
  const Outcome r = batch({"-"}, asLines(input));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const std::vector<json> lines = parseLines(r.out);
  ASSERT_EQ(lines.size(), input.size()) << r.out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["index"], i);
    const bool ok = i == 0 || i == 7;
    EXPECT_EQ(lines[i].contains("error"), !ok) << lines[i];
    EXPECT_EQ(lines[i].contains("valid"), ok) << lines[i];
    if (!ok) {
      const std::string e = lines[i]["error"];
      // <stdin>:LINE:COL: ...: the input line it came from
      EXPECT_EQ(e.rfind("<stdin>:" + std::to_string(i + 1) + ":", 0), 0u) << e;
    }
  }
  EXPECT_EQ(lines[0]["id"], "g");
  EXPECT_EQ(lines[1]["id"], "mp");  // the id of a feature that is no road is still known
  EXPECT_EQ(lines[2]["id"], 7);
  EXPECT_NE(lines[1]["error"].get<std::string>().find("\"MultiPolygon\" is not supported"),
            std::string::npos);
  EXPECT_NE(lines[2]["error"].get<std::string>().find("geometry.type: \"LineString\""),
            std::string::npos);
  EXPECT_NE(lines[4]["error"].get<std::string>().find("no geometry"), std::string::npos);
  // In a collection the error names features[i].
  const Outcome c = batch(
      {"-"},
      asCollection(input.size() > 5 ? std::vector<std::string>{good, input[1], good} : input));
  EXPECT_EQ(c.code, 1);
  const std::vector<json> cl = parseLines(c.out);
  ASSERT_EQ(cl.size(), 3u);
  EXPECT_NE(cl[1]["error"].get<std::string>().find(
                "features[1].geometry.type: \"MultiPolygon\" is not supported"),
            std::string::npos)
      << cl[1];
}

TEST(Batch, AnInputThatIsUnreadableAsAWholeExitsTwo) {
  spit(dir() + "/not_json.txt", "hello world\n");
  spit(dir() + "/array.json", "[{\"type\": \"Polygon\"}]\n");
  const std::string good = featureJson("", {circle(5, 1)});
  spit(dir() + "/unterminated.geojson",
       "{\"type\": \"FeatureCollection\", \"features\": [" + good + ", " + good);
  for (const std::string name :
       {"not_json.txt", "array.json", "missing.ndjson", ".", "unterminated.geojson"}) {
    const Outcome r = batch({name});
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_TRUE(roadloop::test::oneErrorLine(r)) << name;
    EXPECT_NE(r.err.find(name == "." ? "cannot read" : name), std::string::npos) << r.err;
  }
  // What was read before the failure is out (both features: the input ends after the second).
  const Outcome r = batch({"unterminated.geojson"});
  EXPECT_EQ(splitLines(r.out).size(), 2u) << r.out;
  EXPECT_NE(r.err.find("unterminated"), std::string::npos) << r.err;
  // Bad usage.
  for (const std::vector<std::string>& args : {std::vector<std::string>{"x.ndjson", "--jobs", "0"},
                                               {"x.ndjson", "--jobs", "-3"},
                                               {"x.ndjson", "--jobs", "many"},
                                               {}}) {
    const Outcome u = batch(args);
    EXPECT_EQ(u.code, 2);
    EXPECT_TRUE(roadloop::test::oneErrorLine(u)) << u.err;
  }
  EXPECT_EQ(roadloop::test::roadloop({"batch"}, dir()).code, 2);
}

TEST(Batch, EmptyInputsGiveNoLinesAndExitZero) {
  for (const std::string input : {"", "\n\n", R"({"type":"FeatureCollection","features":[]})"}) {
    const Outcome r = batch({"-"}, input);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(Batch, HelpReadsWell) {
  const Outcome top = roadloop::test::roadloop({"--help"}, dir());
  EXPECT_NE(top.out.find("batch"), std::string::npos);
  const Outcome b = roadloop::test::roadloop({"batch", "validate", "--help"}, dir());
  EXPECT_EQ(b.code, 0);
  for (const char* word : {"FeatureCollection", "NDJSON", "--jobs", "INPUT", "index", "error"})
    EXPECT_NE(b.out.find(word), std::string::npos) << word << "\n" << b.out;
}

/// A child with pipes on stdin and stdout.
struct Piped {
  pid_t pid = -1;
  int in = -1, out = -1;
};

Piped spawnPiped(const std::vector<std::string>& args, const std::string& errFile) {
  int toChild[2], fromChild[2];
  if (pipe(toChild) != 0 || pipe(fromChild) != 0) return {};
  std::vector<std::string> argv{ROADLOOP_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int e = open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (e < 0 || dup2(toChild[0], 0) < 0 || dup2(fromChild[1], 1) < 0 || dup2(e, 2) < 0) _exit(126);
    close(toChild[1]);
    close(fromChild[0]);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  close(toChild[0]);
  close(fromChild[1]);
  return {pid, toChild[1], fromChild[0]};
}

bool writeAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

/// Reads until `text` holds a '\n' or the child closes stdout; false after `seconds` without.
bool readLine(int fd, std::string& text, int seconds) {
  char buffer[4096];
  while (text.find('\n') == std::string::npos) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, seconds * 1000) <= 0) return false;
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return true;
}

TEST(Batch, OutputStartsBeforeTheInputEnds) {
  signal(SIGPIPE, SIG_IGN);
  const std::string good = featureJson("1", {circle(50, 10)});
  for (const bool collection : {false, true}) {
    std::string head, tail;
    if (collection) {
      head = "{\"type\":\"FeatureCollection\",\"features\":[" + good + "," + good + ",";
      tail = good + "]}";
    } else {
      head = good + "\n" + good + "\n";
      tail = good + "\n";
    }
    const Piped child = spawnPiped({"batch", "validate", "-", "--jobs", "2"}, dir() + "/piped.err");
    ASSERT_GT(child.pid, 0);
    ASSERT_TRUE(writeAll(child.in, head));
    std::string out;
    // The input is still open: a line can only come from streaming (the limit is for a
    // broken build, which would otherwise hang here; it is no timing).
    const bool got = readLine(child.out, out, 120);
    EXPECT_TRUE(got) << "no output line while the input was open (collection " << collection << ")";
    EXPECT_EQ(json::parse(out.substr(0, out.find('\n')))["index"], 0);
    ASSERT_TRUE(writeAll(child.in, tail));
    close(child.in);
    char buffer[4096];
    for (ssize_t n; (n = read(child.out, buffer, sizeof buffer)) > 0;)
      out.append(buffer, static_cast<std::size_t>(n));
    close(child.out);
    int status = 0;
    waitpid(child.pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(dir() + "/piped.err");
    EXPECT_EQ(splitLines(out).size(), 3u) << out;
  }
}

/// ASan keeps freed memory in a quarantine (256 MiB by default) that would grow with the
/// number of features, not with what the batch holds: keep it small in the children.
void smallQuarantine() {
  const char* now = std::getenv("ASAN_OPTIONS");
  const std::string options = std::string(now ? now : "") + ":quarantine_size_mb=8";
  setenv("ASAN_OPTIONS", options.c_str(), 1);
}

TEST(Batch, ManyFeaturesOnStdinRunInBoundedMemory) {
  smallQuarantine();
  // 120 000 features of ~470 bytes: 56 MB of input, and much more held as parsed roads. The
  // input goes to a file a feature at a time: the child's peak RSS (from wait4) starts from
  // this process's size when it forks, which must stay small for the figure to mean anything.
  const auto write = [](const std::string& path, int count) {
    std::ofstream f(path, std::ios::binary);
    std::size_t bytes = 0;
    for (int i = 0; i < count; ++i) {
      std::string s =
          R"({"type":"Feature","id":)" + std::to_string(i) +
          R"(,"properties":{"name":"a road with a name long enough to take some room"},)"
          R"("geometry":{"type":"Polygon","coordinates":[[)";
      for (int k = 0; k < 12; ++k)
        s += "[" + std::to_string(i + k * 1.25) + "," + std::to_string(k * k * 0.5) + "],";
      s += "[" + std::to_string(i + 0.0) + ",0.0]]]}}\n";
      f << s;
      bytes += s.size();
    }
    return bytes;
  };
  const std::size_t bigBytes = write(dir() + "/many.ndjson", 120000);
  write(dir() + "/few.ndjson", 1000);
  ASSERT_GT(bigBytes, 50u << 20);
  const auto onStdin = [](const std::string& file) {
    return roadloop::test::run(
        {"/bin/sh", "-c",
         std::string("exec ") + ROADLOOP_EXE + " batch validate - --jobs 2 < " + file},
        dir(), "", std::chrono::seconds(600));
  };
  const Outcome s = onStdin("few.ndjson");
  const Outcome b = onStdin("many.ndjson");
  ASSERT_EQ(s.code, 0) << s.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(std::count(b.out.begin(), b.out.end(), '\n'), 120000);
  EXPECT_EQ(std::count(s.out.begin(), s.out.end(), '\n'), 1000);
  std::printf("peak RSS: 1000 features %ld KiB, 120000 features (%zu MB) %ld KiB\n", s.maxRssKb,
              bigBytes >> 20, b.maxRssKb);
  // Holding the input alone would add 56 MB; the batch may add a few buffers.
  EXPECT_LT(b.maxRssKb, s.maxRssKb + 16 * 1024);
}

TEST(Batch, LargeFeaturesRunInBoundedMemory) {
  smallQuarantine();
  // Features of ~2.4 MB (a 60 000-vertex circle each): 8 of them (19 MB) and 48 (117 MB).
  // The batch holds at most 64 MB of read but unwritten features (then waits for the writer
  // to halve it), whatever its slots would allow, and gives back a slot's buffer after a
  // large feature; so the 40 more features may add less than that, not their 98 MB.
  const auto batchOf = [](int count) {
    const std::string name = "large" + std::to_string(count) + ".ndjson";
    std::size_t bytes = 0;
    {
      std::ofstream f(dir() + "/" + name, std::ios::binary);
      for (int i = 0; i < count; ++i) {
        const std::string s = featureJson(std::to_string(i), {circle(60000, 1000 + i)}) + "\n";
        f << s;
        bytes += s.size();
      }
    }
    const Outcome b = roadloop::test::run(
        {"/bin/sh", "-c",
         std::string("exec ") + ROADLOOP_EXE + " batch validate - --jobs 2 < " + name},
        dir(), "", std::chrono::seconds(600));
    EXPECT_EQ(b.code, 0) << b.err;
    const std::vector<json> lines = parseLines(b.out);
    EXPECT_EQ(lines.size(), static_cast<std::size_t>(count));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      EXPECT_EQ(lines[i]["index"], i);
      EXPECT_EQ(lines[i]["vertices"], 60000);
    }
    std::printf("peak RSS: %d features (%zu MB) %ld KiB\n", count, bytes >> 20, b.maxRssKb);
    return std::pair{bytes, b.maxRssKb};
  };
  const auto [fewBytes, fewKb] = batchOf(8);
  const auto [manyBytes, manyKb] = batchOf(48);
  ASSERT_GT(manyBytes - fewBytes, 90u << 20);
  EXPECT_LT(manyKb, fewKb + 64 * 1024);
}

// ---- GEOS (shapely) as a peer oracle ------------------------------------------------------

TEST(Batch, VerdictsAgreeWithShapelyOnRandomRoads) {
  if (std::system("/usr/bin/python3 -c 'import shapely' 2>/dev/null") != 0)
    ROADLOOP_SKIP_OR_FAIL_IN_CI("python3-shapely is not installed");
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(0, 12), size(3, 7), holes(0, 2), loopKind(0, 1);
  std::string input;
  int count = 0;
  while (count < 2000) {
    std::vector<Ring> rings;
    if (loopKind(rng) == 0) {
      rings.push_back({{0, 0}, {12, 0}, {12, 12}, {0, 12}});
    } else {
      Ring loop(static_cast<std::size_t>(size(rng)));
      for (auto& p : loop) p = {coord(rng), coord(rng)};
      rings.push_back(loop);
    }
    const int h = holes(rng);
    for (int k = 0; k < h; ++k) {
      Ring hole(static_cast<std::size_t>(size(rng)));
      for (auto& p : hole) p = {coord(rng), coord(rng)};
      rings.push_back(hole);
    }
    // GEOS tolerates repeated points; we refuse them. Compare only where both agree on that.
    bool repeated = false;
    for (const Ring& r : rings) {
      std::set<std::pair<double, double>> seen;
      for (const auto& p : r) repeated |= !seen.insert(p).second;
    }
    if (repeated) continue;
    input += featureJson(std::to_string(count), rings) + "\n";
    ++count;
  }
  spit(dir() + "/random.ndjson", input);
  const Outcome b = batch({"random.ndjson"});
  ASSERT_EQ(b.code, 1) << b.err;
  const std::string script =
      "import json, sys\n"
      "from shapely.geometry import shape\n"
      "for line in open(sys.argv[1]):\n"
      "    print(int(shape(json.loads(line)['geometry']).is_valid))\n";
  spit(dir() + "/shapely_loop.py", script);
  const std::string verdicts = dir() + "/shapely.txt";
  ASSERT_EQ(std::system(("/usr/bin/python3 " + dir() + "/shapely_loop.py " + dir() +
                         "/random.ndjson > " + verdicts)
                            .c_str()),
            0);
  const std::vector<std::string> geos = splitLines(slurp(verdicts));
  const std::vector<json> lines = parseLines(b.out);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(count));
  ASSERT_EQ(geos.size(), lines.size());
  int valid = 0, disagree = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool ours = lines[i].at("valid").get<bool>();
    valid += ours;
    if (ours != (geos[i] == "1") && ++disagree <= 20)
      ADD_FAILURE() << "road " << i << ": ours " << ours << ", GEOS " << geos[i] << ": "
                    << lines[i].dump();
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(valid, 200);
  EXPECT_LT(valid, count - 200);
}

}  // namespace
