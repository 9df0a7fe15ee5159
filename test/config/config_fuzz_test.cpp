// Mutation fuzzing of every shipped YAML input: deleted and duplicated lines, swapped lines,
// numbers replaced by extremes, words, lists and maps, truncation, control bytes and invalid
// UTF-8, broken indentation. Every mutant must either be refused with a ConfigError that names
// its file, or load; a sample of the loaded ones is run (briefly, on the simulated clock) and
// must end completed or in the supervisor's safe stop. Nothing else may happen: no other
// exception, no crash, no hang (ctest's timeout). One run uses a fixed seed, one a seed from the
// clock (printed, to reproduce it with SEACTL_FUZZ_SEED).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"
#include "seactl/hal/backends.h"

namespace seactl::config {
namespace {

struct Target {
  const char* file;  // mutated, relative to config/
  const char* run;   // run file that reads it
};

const Target kTargets[] = {
    {"srpar/run_default.yaml", "srpar/run_default.yaml"},
    {"srpar/run_hinf.yaml", "srpar/run_hinf.yaml"},
    {"srpar/run_markov.yaml", "srpar/run_markov.yaml"},
    {"srpar/platform.yaml", "srpar/run_open_loop.yaml"},
    {"srpar/patients/table1_subject.yaml", "srpar/run_open_loop.yaml"},
    {"srpar/prescriptions/table1_subject.yaml", "srpar/run_default.yaml"},
    {"srpar/run_paper.yaml", "srpar/run_paper.yaml"},
    {"srpar/design_rrdmjls.yaml", "srpar/run_paper.yaml"},
    {"srpar/gains_rrdmjls.yaml", "srpar/run_paper.yaml"},
    {"srpar/design_rrdmjls_rig.yaml", "srpar/run_default.yaml"},
    {"srpar/gains_rrdmjls_rig.yaml", "srpar/run_default.yaml"},
    {"srpar/hinf_synthesized_1khz.yaml", "srpar/run_hinf.yaml"},
    {"srpar/hinf_synthesized.yaml", "srpar/run_hinf.yaml"},
    {"srpar/run_hinf_rig.yaml", "srpar/run_hinf_rig.yaml"},
    {"srpar/hinf_rig_1khz.yaml", "srpar/run_hinf_rig.yaml"},
    {"srpar/hinf_rig.yaml", "srpar/run_hinf_rig.yaml"},
    {"fourbythree/run_default.yaml", "fourbythree/run_default.yaml"},
    {"fourbythree/joint1.yaml", "fourbythree/run_default.yaml"},
    {"fourbythree/payloads/disk_0.5kg.yaml", "fourbythree/run_default.yaml"},
    {"urdf/srpar.urdf", "srpar/run_open_loop.yaml"},
    {"urdf/fourbythree_joint1.urdf", "fourbythree/run_default.yaml"},
};

const char* const kValues[] = {
    "1e308",  "-1e308", ".nan",         ".inf",   "-.inf",       "0",
    "-0",     "abc",    "[1, 2]",       "{a: 1}", "''",          "99999999999999999999",
    "1e-320", "-1",     "true",         "~",      "\"\\u0000\"", "1e999",
    "0x10",   "&a",     "!!binary aGk="};

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b <= s.size()) {
    const std::size_t e = s.find('\n', b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& l) {
  std::string s;
  for (std::size_t i = 0; i < l.size(); ++i) s += l[i] + (i + 1 < l.size() ? "\n" : "");
  return s;
}

/// Where the numbers of a text are: [-+]digits[.digits][e[-+]digits], as (position, length).
std::vector<std::pair<std::size_t, std::size_t>> number_spans(const std::string& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const auto digit = [&](std::size_t i) { return i < t.size() && t[i] >= '0' && t[i] <= '9'; };
  std::size_t i = 0;
  while (i < t.size()) {
    std::size_t b = i, j = i;
    if (t[j] == '-' || t[j] == '+') ++j;
    const std::size_t digits_from = j;
    while (digit(j)) ++j;
    if (j < t.size() && t[j] == '.' && digit(j + 1)) {
      ++j;
      while (digit(j)) ++j;
    }
    if (j == digits_from) {
      ++i;
      continue;
    }
    if (j < t.size() && (t[j] == 'e' || t[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < t.size() && (t[k] == '-' || t[k] == '+')) ++k;
      if (digit(k)) {
        while (digit(k)) ++k;
        j = k;
      }
    }
    out.emplace_back(b, j - b);
    i = j;
  }
  return out;
}

std::string mutate(const std::string& text, std::mt19937_64& rng) {
  std::vector<std::string> l = lines_of(text);
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  const std::size_t i = pick(l.size());
  switch (rng() % 8) {
    case 0:  // delete a line
      l.erase(l.begin() + static_cast<long>(i));
      return join(l);
    case 1:  // duplicate a line (a duplicate key, or a second list entry)
      l.insert(l.begin() + static_cast<long>(i), l[i]);
      return join(l);
    case 2:  // swap two lines
      std::swap(l[i], l[pick(l.size())]);
      return join(l);
    case 3: {  // a number (or an attribute value) replaced by something else
      const std::vector<std::pair<std::size_t, std::size_t>> spans = number_spans(text);
      if (spans.empty()) return text;
      const auto [pos, len] = spans[pick(spans.size())];
      std::string out = text;
      out.replace(pos, len, kValues[pick(std::size(kValues))]);
      return out;
    }
    case 4:  // truncated
      return text.substr(0, pick(text.size() + 1));
    case 5: {  // control bytes and invalid UTF-8 in a line
      static const char* const junk[] = {"\x01", "\xff\xfe", "\t", "\r", "\x7f", "\xc3\x28"};
      std::string& line = l[i];
      line.insert(pick(line.size() + 1), junk[pick(std::size(junk))]);
      return join(l);
    }
    case 6:  // indentation broken
      l[i] = (rng() % 2 ? "  " : "") + l[i].substr(std::min<std::size_t>(l[i].size(), rng() % 3));
      return join(l);
    default: {  // a line moved into another mapping
      const std::string moved = l[i];
      l.erase(l.begin() + static_cast<long>(i));
      l.insert(l.begin() + static_cast<long>(pick(l.size() + 1)), moved);
      return join(l);
    }
  }
}

struct Counts {
  long refused = 0, loaded = 0, ran = 0, completed = 0, safe_stops = 0;
};

Counts fuzz(std::uint64_t seed, long cases) {
  test::ConfigSandbox box;
  std::mt19937_64 rng(seed);
  Counts c;
  std::vector<std::string> originals;
  for (const Target& t : kTargets) originals.push_back(box.read(t.file));
  for (long k = 0; k < cases; ++k) {
    const std::size_t ti = static_cast<std::size_t>(rng() % std::size(kTargets));
    const Target& t = kTargets[ti];
    const std::string mutant = mutate(originals[ti], rng);
    box.write(t.file, mutant);
    try {
      RunConfig rc = load_run_config(box.path(t.run));
      ++c.loaded;
      if (k % 10 == 0) {  // run a sample of the accepted mutants, briefly
        rc.loop.clock = ClockKind::kSimulated;
        rc.loop.duration = 0.05;
        rc.telemetry.enabled = false;
        const run::RunSummary s = hal::run_rig(rc);
        ++c.ran;
        if (s.outcome == run::RunOutcome::kCompleted) ++c.completed;
        if (s.outcome == run::RunOutcome::kFault) ++c.safe_stops;
        EXPECT_TRUE(s.outcome == run::RunOutcome::kCompleted ||
                    s.outcome == run::RunOutcome::kFault)
            << "case " << k << " (seed " << seed << ") in " << t.file << ": "
            << to_string(s.outcome) << " " << s.stop_reason;
      }
    } catch (const ConfigError& e) {
      ++c.refused;
      // The message names a file of the run (the mutated one, or the one it made unreadable).
      EXPECT_FALSE(e.file().empty()) << "case " << k << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << k << " (seed " << seed << ") in " << t.file
                    << ": an exception that is not a ConfigError: " << e.what() << "\n--- mutant:\n"
                    << mutant.substr(0, 2000);
    }
    box.write(t.file, originals[ti]);
    if (::testing::Test::HasFailure()) break;
  }
  return c;
}

long cases() {
  const char* n = std::getenv("SEACTL_FUZZ_CASES");
  return n ? std::atol(n) : 10000;
}

void report(const char* what, std::uint64_t seed, const Counts& c) {
  std::printf(
      "[ measured ] %s seed %llu: %ld refused with a named error, %ld loaded; of %ld run, %ld "
      "completed, %ld ended in a safe stop\n",
      what, static_cast<unsigned long long>(seed), c.refused, c.loaded, c.ran, c.completed,
      c.safe_stops);
}

TEST(ConfigFuzz, FixedSeed) {
  const Counts c = fuzz(12345, cases());
  report("fixed", 12345, c);
  EXPECT_GT(c.refused, 0);
  EXPECT_GT(c.loaded, 0);  // comments and harmless edits load: the fuzz reaches the loop too
}

TEST(ConfigFuzz, RotatingSeed) {
  const char* s = std::getenv("SEACTL_FUZZ_SEED");
  const std::uint64_t seed =
      s ? std::strtoull(s, nullptr, 10)
        : static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  const Counts c = fuzz(seed, cases());
  report("rotating (SEACTL_FUZZ_SEED to reproduce)", seed, c);
}

}  // namespace
}  // namespace seactl::config
