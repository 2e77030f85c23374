// A seeded mutation fuzzer for every reader of user files: designs (read, validated and simulated),
// experiments, pipelines, evolution checkpoints, trial plans, filled trial sheets and the materials
// database. Each input is a corpus file with 1-4 random mutations; a reader must accept it or refuse it
// with an InputError, never crash, hang or throw anything else.
//
//   fuzz_readers READER CORPUS_DIR INPUTS [SEED]
//
// READER: design, experiment, pipeline, checkpoint, plan, trial_csv, database. Prints one summary line:
// inputs, accepted, refused, other exceptions (each is a finding), seconds. Exit 1 on any finding. A crash
// (a signal) leaves the input in fuzz-crash-READER.txt in the working folder; an input over 20 s is a
// hang and is kept the same way.
//
//   fuzz_readers judge-READER CORPUS_DIR INPUTS [SEED]     (READER: design, experiment, plan)
//
// The judge: each corpus file is first read and written back by finforge's own writer (what `evolve`,
// `materials apply` and `trials plan` write), then one value of that file is changed (a number scaled,
// a string or flag altered, a key renamed). A reader must refuse the mutant or read something else: a
// mutant read back to the same file is a value silently ignored, and a finding.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/json_reader.h"
#include "evolve/evolution_runner.h"
#include "evolve/experiment.h"
#include "materials/material_database.h"
#include "pipeline/pipeline.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "trials/trial_analysis.h"
#include "trials/trial_plan.h"

namespace {

using namespace finforge;

// The input under test, kept where a signal handler can write it out (write() is async-signal-safe).
std::string g_current;
int g_crash_fd = -1;

void on_fatal(int sig) {
  if (g_crash_fd >= 0) {
    [[maybe_unused]] const auto n = ::write(g_crash_fd, g_current.data(), g_current.size());
  }
  const char* what = sig == SIGALRM ? "fuzz_readers: hang (input over 20 s), input kept\n"
                                    : "fuzz_readers: crash (signal), input kept\n";
  [[maybe_unused]] const auto m = ::write(2, what, std::strlen(what));
  ::signal(sig, SIG_DFL);
  ::raise(sig == SIGALRM ? SIGABRT : sig);
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::vector<std::string> kTokens = {"1e308",
                                          "-1",
                                          "0",
                                          "5e-324",
                                          "-0",
                                          "null",
                                          "[]",
                                          "{}",
                                          "\"\"",
                                          "nan",
                                          "true",
                                          "\"x\"",
                                          "9223372036854775808",
                                          "1e-320",
                                          "-1e308",
                                          "1e9",
                                          "\"RGD835\"",
                                          "[[[[[[[[",
                                          "]]]]",
                                          ",",
                                          ":",
                                          "\"",
                                          "\xEF\xBB\xBF",
                                          "\r",
                                          "\r\n",
                                          "0x11",
                                          "1e400",
                                          "2147483648",
                                          "-2147483649",
                                          "\"FLX930\""};

// One random edit of `s`.
void mutate_once(std::string& s, std::mt19937_64& rng) {
  const auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 8) {
    case 0:  // flip a byte
      if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << (rng() % 8));
      break;
    case 1: {  // delete a range
      const std::size_t at = pick(s.size()), n = std::min<std::size_t>(1 + pick(32), s.size() - at);
      s.erase(at, n);
      break;
    }
    case 2: {  // duplicate a range
      const std::size_t at = pick(s.size()), n = std::min<std::size_t>(1 + pick(64), s.size() - at);
      s.insert(pick(s.size()), s.substr(at, n));
      break;
    }
    case 3:  // insert a token
      s.insert(pick(s.size() + 1), kTokens[pick(kTokens.size())]);
      break;
    case 4: {  // replace a number by a token
      std::vector<std::size_t> numbers;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (std::isdigit(static_cast<unsigned char>(s[i])) &&
            (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1]))))
          numbers.push_back(i);
      if (numbers.empty()) break;
      const std::size_t at = numbers[pick(numbers.size())];
      std::size_t end = at;
      while (end < s.size() && (std::isdigit(static_cast<unsigned char>(s[end])) || s[end] == '.' ||
                                s[end] == 'e' || s[end] == '-'))
        ++end;
      s.replace(at, end - at, kTokens[pick(16)]);
      break;
    }
    case 5:  // truncate
      s.resize(pick(s.size() + 1));
      break;
    case 6: {  // nest deeply (rarely very deeply)
      const std::size_t depth = rng() % 16 == 0 ? 100000 : 1 + pick(200);
      s = std::string(depth, '[') + s + std::string(depth, ']');
      break;
    }
    default: {  // swap two lines
      std::vector<std::size_t> starts{0};
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '\n') starts.push_back(i + 1);
      if (starts.size() < 3) break;
      const std::size_t a = pick(starts.size() - 1), b = pick(starts.size() - 1);
      const std::string la = s.substr(starts[a], starts[a + 1] - starts[a]);
      const std::string lb = s.substr(starts[b], starts[b + 1] - starts[b]);
      if (a < b) {
        s.replace(starts[b], lb.size(), la);
        s.replace(starts[a], la.size(), lb);
      }
      break;
    }
  }
}

// What each reader does with one input; an InputError is a refusal.
struct Readers {
  explicit Readers(std::filesystem::path dir) : corpus(std::move(dir)) {}
  const std::filesystem::path corpus;
  std::optional<TrialPlan> plan;            // trial_csv: the plan the sheets belong to
  std::optional<ExperimentDef> experiment;  // checkpoint: the experiment it must belong to
  nlohmann::json printer = parse_json_text(read_all(corpus / ".." / "printer.json"), "printer");

  void run(const std::string& reader, const std::string& text) {
    if (reader == "design") {
      FinDesign d = design_from_json(parse_json_text(text, "design"), "design", &default_material_database());
      validate(d);
      d.simulation.duration_s = std::min(d.simulation.duration_s, 0.2);  // ODE sees the fuzzed values
      simulate(make_model(d));
    } else if (reader == "experiment") {
      experiment_from_json(parse_json_text(text, "experiment"), "experiment",
                           shared_default_material_database(), (corpus / ".." / "design").string());
    } else if (reader == "pipeline") {
      pipeline_from_json(parse_json_text(text, "pipeline"), "pipeline", shared_default_material_database(),
                         corpus.string());
    } else if (reader == "checkpoint") {
      validate_checkpoint(parse_json_text(text, "checkpoint"), *experiment, "checkpoint");
    } else if (reader == "plan") {
      plan_from_json(parse_json_text(text, "plan"), "plan", &default_material_database());
    } else if (reader == "trial_csv") {
      read_filled_sheet(text, "sheet", *plan);
    } else if (reader == "database") {
      material_database_from_json(parse_json_text(text, "database"), "database", printer, "printer");
    } else {
      throw std::invalid_argument("unknown reader " + reader);
    }
  }
};

// The reader's interpretation of `text`, written back by finforge's own writer.
std::string read_and_write_back(const std::string& reader, const std::string& text,
                                const std::filesystem::path& corpus) {
  const nlohmann::json doc = parse_json_text(text, reader);
  if (reader == "design")
    return design_to_json(design_from_json(doc, "design", &default_material_database())).dump();
  if (reader == "experiment")
    return experiment_to_json(experiment_from_json(doc, "experiment", shared_default_material_database(),
                                                   (corpus / ".." / "design").string()))
        .dump();
  if (reader == "plan") return plan_to_json(plan_from_json(doc, "plan", &default_material_database())).dump();
  throw std::invalid_argument("no judge for reader " + reader);
}

// Every leaf of `doc` (numbers, strings, booleans) as a JSON pointer.
void leaves(const nlohmann::json& doc, const std::string& at, std::vector<std::string>& out) {
  if (doc.is_object()) {
    for (const auto& [k, v] : doc.items()) leaves(v, at + "/" + k, out);
  } else if (doc.is_array()) {
    for (std::size_t i = 0; i < doc.size(); ++i) leaves(doc[i], at + "/" + std::to_string(i), out);
  } else if (!doc.is_null()) {
    out.push_back(at);
  }
}

// One changed value at `where` in `doc`: what was done, for the finding's message.
std::string change_value(nlohmann::json& doc, const std::string& where, std::mt19937_64& rng) {
  const nlohmann::json::json_pointer ptr(where);
  nlohmann::json& v = doc[ptr];
  if (rng() % 5 == 0 && ptr.parent_pointer() != nlohmann::json::json_pointer() &&
      doc[ptr.parent_pointer()].is_object()) {  // rename the key: an unknown key must be refused
    nlohmann::json& parent = doc[ptr.parent_pointer()];
    const std::string key = ptr.back();
    parent[key + "_x"] = v;
    parent.erase(key);
    return "key renamed to " + key + "_x";
  }
  if (v.is_boolean()) {
    v = !v.get<bool>();
  } else if (v.is_number_integer()) {
    v = v.get<long long>() + (rng() % 2 == 0 ? 1 : -1);
  } else if (v.is_number()) {
    static const double kFactors[] = {1.5, 0.5, 1.01, -1.0, 3.0};
    const double x = v.get<double>();
    v = x == 0.0 ? 0.25 : x * kFactors[rng() % 5];
  } else if (v.is_string()) {
    v = v.get<std::string>() + "x";
  }
  return "value set to " + v.dump();
}

// The judge over one reader; returns the findings (mutants read back unchanged).
int judge(const std::string& reader, const std::vector<std::string>& corpus, const std::filesystem::path& dir,
          long inputs, std::uint64_t seed) {
  std::vector<nlohmann::json> written;  // finforge's own files
  for (const std::string& text : corpus)
    written.push_back(nlohmann::json::parse(read_and_write_back(reader, text, dir)));
  std::mt19937_64 rng(seed);
  long refused = 0, changed = 0, ignored = 0;
  for (long i = 0; i < inputs; ++i) {
    const std::size_t c = rng() % written.size();
    std::vector<std::string> paths;
    leaves(written[c], "", paths);
    nlohmann::json mutant = written[c];
    const std::string where = paths[rng() % paths.size()];
    const std::string what = change_value(mutant, where, rng);
    try {
      if (read_and_write_back(reader, mutant.dump(), dir) == written[c].dump()) {
        if (++ignored <= 10)
          std::cerr << "fuzz_readers: judge-" << reader << ": " << where << ": " << what
                    << " was accepted and read back unchanged\n";
      } else {
        ++changed;
      }
    } catch (const InputError&) {
      ++refused;
    }
  }
  std::printf("judge %s: %ld mutants, %ld refused, %ld read differently, %ld ignored (findings)\n",
              reader.c_str(), inputs, refused, changed, ignored);
  return ignored == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: fuzz_readers READER CORPUS_DIR INPUTS [SEED]\n";
    return 2;
  }
  const std::string mode = argv[1];
  const bool judging = mode.rfind("judge-", 0) == 0;
  const std::string reader = judging ? mode.substr(6) : mode;
  const std::filesystem::path corpus_dir = std::filesystem::path(argv[2]) / reader;
  const long inputs = std::stol(argv[3]);
  const std::uint64_t seed = argc > 4 ? std::stoull(argv[4]) : 1;
  std::vector<std::string> corpus;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(corpus_dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) corpus.push_back(read_all(f));
  if (corpus.empty()) {
    std::cerr << "fuzz_readers: no corpus in " << corpus_dir << '\n';
    return 2;
  }
  if (judging) return judge(reader, corpus, corpus_dir, inputs, argc > 4 ? std::stoull(argv[4]) : 1);
  Readers readers(corpus_dir);
  if (reader == "trial_csv")
    readers.plan = plan_from_json(parse_json_text(read_all(corpus_dir / ".." / "plan.json"), "plan"), "plan",
                                  &default_material_database());
  if (reader == "checkpoint")
    readers.experiment = read_experiment_file((corpus_dir / ".." / "checkpoint_experiment.json").string(),
                                              shared_default_material_database());
  const std::string crash_file = "fuzz-crash-" + reader + ".txt";
  g_crash_fd = ::open(crash_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL, SIGALRM}) ::signal(sig, on_fatal);

  // The corpus itself must load, or the mutations explore nothing but refusals.
  for (std::size_t c = 0; c < corpus.size(); ++c) {
    try {
      readers.run(reader, corpus[c]);
    } catch (const std::exception& e) {
      std::cerr << "fuzz_readers: corpus file " << files[c] << " does not load: " << e.what() << '\n';
      return 1;
    }
  }
  std::mt19937_64 rng(seed);
  long accepted = 0, refused = 0, other = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < inputs; ++i) {
    std::string text = corpus[rng() % corpus.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) mutate_once(text, rng);
    g_current = text;
    ::alarm(20);
    try {
      readers.run(reader, text);
      ++accepted;
    } catch (const InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      if (++other <= 5) std::cerr << "fuzz_readers: " << reader << " input " << i << ": " << e.what() << '\n';
    }
    ::alarm(0);
  }
  ::close(g_crash_fd);
  std::filesystem::remove(crash_file);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "fuzz %s: %ld inputs, %ld accepted, %ld refused, %ld other exceptions, 0 crashes, 0 hangs, %.1f s\n",
      reader.c_str(), inputs, accepted, refused, other, seconds);
  return other == 0 ? 0 : 1;
}
