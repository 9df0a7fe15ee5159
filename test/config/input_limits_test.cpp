// What a file can do to seactl: only regular files of bounded size are read, a URDF's nesting is
// bounded before it is parsed, keys are plain words, and the telemetry URL cannot point at an
// input of the run or outside the multicast range. Each is a named ConfigError at load, so
// check-config refuses what run would.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/input_file.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

/// Loads `run` and expects a ConfigError whose message names `file` and contains `says`.
void expect_refused(const std::filesystem::path& run, const std::string& file,
                    const std::string& says, const std::string& key = "") {
  try {
    load_run_config(run);
    FAIL() << "loaded without an error; expected: " << says;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(says), std::string::npos) << what;
    if (!key.empty()) {
      EXPECT_EQ(e.key_path(), key) << what;
    }
  }
}

TEST(InputFiles, AFifoADeviceAndADirectoryAreRefusedNotRead) {
  // A FIFO would block the loader forever; /dev/zero would never end; a directory is no file.
  for (const std::string& target :
       {std::string("gains_fifo.yaml"), std::string("/dev/zero"), std::string("patients")}) {
    test::ConfigSandbox b2;
    if (target == "gains_fifo.yaml") {
      ASSERT_EQ(mkfifo(b2.path("srpar/gains_fifo.yaml").c_str(), 0600), 0);
    }
    b2.replace("srpar/run_default.yaml", "gains: gains_rrdmjls_rig.yaml", "gains: " + target);
    expect_refused(b2.path("srpar/run_default.yaml"), target == "/dev/zero" ? "/dev/zero" : target,
                   "to be a regular file");
  }
}

TEST(InputFiles, AnOversizedFileIsRefused) {
  test::ConfigSandbox box;
  std::string big = box.read("srpar/patients/table1_subject.yaml");
  big += "\n#" + std::string(kMaxInputFileBytes, 'x') + "\n";
  box.write("srpar/patients/table1_subject.yaml", big);
  expect_refused(box.path("srpar/run_open_loop.yaml"), "table1_subject.yaml", "of at most");
}

TEST(InputFiles, AKeyThatIsAListOrAMapIsANamedError) {
  for (const char* key : {"? [a, b]\n  : 1\n", "? {a: 1}\n  : 1\n"}) {
    test::ConfigSandbox box;
    box.replace("srpar/run_open_loop.yaml", "telemetry:\n", std::string("telemetry:\n  ") + key);
    expect_refused(box.path("srpar/run_open_loop.yaml"), "run_open_loop.yaml", "to be a plain word",
                   "telemetry");
  }
}

TEST(InputFiles, ADeeplyNestedUrdfIsRefusedBeforeTheParserRecurses) {
  // 50,000 levels overflowed the XML parser's stack; the depth is checked on the text first.
  test::ConfigSandbox box;
  std::string urdf = box.read("urdf/srpar.urdf");
  std::string deep;
  for (int i = 0; i < 50000; ++i) deep += "<x>";
  for (int i = 0; i < 50000; ++i) deep += "</x>";
  urdf.replace(urdf.find("<link name=\"base_link\"/>"), 0, deep);
  box.write("urdf/srpar.urdf", urdf);
  expect_refused(box.path("srpar/run_open_loop.yaml"), "srpar.urdf",
                 "nested at most 64 elements deep");
}

/// The srpar URDF with `inject` written before its base link.
void inject_into_urdf(const test::ConfigSandbox& box, const std::string& inject) {
  std::string urdf = box.read("urdf/srpar.urdf");
  urdf.replace(urdf.find("<link name=\"base_link\"/>"), 0, inject);
  box.write("urdf/srpar.urdf", urdf);
}

std::string repeated(const std::string& s, int n) {
  std::string out;
  out.reserve(s.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

struct HiddenNesting {
  const char* name;
  const char* before;  // once, before the nesting
  const char* level;   // one level, written 50,000 times
  const char* says;
};

void PrintTo(const HiddenNesting& h, std::ostream* os) { *os << h.name; }

class UrdfDepthScan : public ::testing::TestWithParam<HiddenNesting> {};

TEST_P(UrdfDepthScan, SeesTheNestingTheXmlParserWould) {
  // Issue 22: `<x a="/>">` opens an element (the '/>' is inside the quotes), but the old scan
  // took it for a self-closing tag: 50,000 of them reached the parser, which crashed. A comment
  // or CDATA opener inside a quoted value, a '<!DOCTYPE' literal or a processing instruction
  // hid the rest of the file from it the same way. Each is now refused before parsing.
  const HiddenNesting& h = GetParam();
  test::ConfigSandbox box;
  inject_into_urdf(box, std::string(h.before) + repeated(h.level, 50000));
  expect_refused(box.path("srpar/run_open_loop.yaml"), "srpar.urdf", h.says);
}

INSTANTIATE_TEST_SUITE_P(
    Issue22, UrdfDepthScan,
    ::testing::Values(
        HiddenNesting{"slash_in_double_quotes", "", "<x a=\"/>\">",
                      "nested at most 64 elements deep"},
        HiddenNesting{"slash_in_single_quotes", "", "<x a='/>'>",
                      "nested at most 64 elements deep"},
        HiddenNesting{"comment_opener_in_a_value", "", "<x a=\"><!--\">",
                      "a '<' inside the value of attribute 'a'"},
        HiddenNesting{"cdata_opener_in_a_value", "", "<x a='<![CDATA['>",
                      "a '<' inside the value of attribute 'a'"},
        HiddenNesting{"comment_opener_in_a_doctype_literal", "<!DOCTYPE robot \"<!--\">", "<x>",
                      "nested at most 64 elements deep"},
        HiddenNesting{"comment_opener_in_a_processing_instruction", "<?seactl <!-- ?>", "<x>",
                      "a '<' inside a processing instruction"},
        HiddenNesting{"doctype_internal_subset", "<!DOCTYPE robot [ <!ENTITY e \"-->\"> ]>", "<x>",
                      "internal subset"},
        HiddenNesting{"stray_closing_tags_first", "</x></x></x>", "<x>",
                      "expected '</robot>', got '</x>'"},
        HiddenNesting{"unquoted_attribute", "", "<x a=/>",
                      "expected a quoted value (\"...\" or '...') of attribute 'a'"}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(InputFiles, AMalformedUrdfIsRefusedWithItsLineAndColumn) {
  test::ConfigSandbox box;
  inject_into_urdf(box, "<x a=\"1\"></y>");
  const std::string urdf = box.read("urdf/srpar.urdf");
  const std::size_t at = urdf.find("</y>");
  const auto line = 1 + std::count(urdf.begin(), urdf.begin() + static_cast<long>(at), '\n');
  const std::size_t column = at - urdf.rfind('\n', at);
  expect_refused(box.path("srpar/run_open_loop.yaml"), "srpar.urdf",
                 "(line " + std::to_string(line) + ", column " + std::to_string(column) +
                     "): expected '</x>', got '</y>'");
}

TEST(InputFiles, AShallowUrdfWithEveryConstructStillLoads) {
  // Comments with markup and quotes in them, CDATA, a DOCTYPE, a processing instruction, values
  // with '>' and '/' in either quotes: what XML allows and both parsers read alike.
  test::ConfigSandbox box;
  std::string urdf = box.read("urdf/srpar.urdf");
  urdf.replace(urdf.find("<robot"), 0, "<!DOCTYPE robot SYSTEM \"urdf.dtd\">\n<?seactl a note?>\n");
  box.write("urdf/srpar.urdf", urdf);
  inject_into_urdf(box,
                   "<!-- <x><x> \" ' > --><![CDATA[ <x><x> ]]>"
                   "<seactl_note text='a > b, \"quoted\" /> here' other=\"it's\"/>\n  ");
  EXPECT_NO_THROW(load_run_config(box.path("srpar/run_open_loop.yaml")));
}

TEST(InputFiles, ANulByteInACommentIsRefused) {
  test::ConfigSandbox box;
  box.write("srpar/run_open_loop.yaml",
            std::string("# a\0b\n", 6) + box.read("srpar/run_open_loop.yaml"));
  expect_refused(box.path("srpar/run_open_loop.yaml"), "run_open_loop.yaml",
                 "line 1, column 4 (byte offset 3): expected UTF-8 text, got a NUL byte");
}

TEST(InputFiles, InvalidUtf8InANameIsRefused) {
  test::ConfigSandbox box;
  const std::string file = "srpar/patients/table1_subject.yaml";
  const std::string text = box.read(file);
  const std::size_t at = text.find("name: table1_subject");
  ASSERT_NE(at, std::string::npos);
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
  box.replace(file, "name: table1_subject", "name: t\xC3(able1_subject");
  expect_refused(box.path("srpar/run_open_loop.yaml"), "table1_subject.yaml",
                 "line " + std::to_string(line) + ", column 8 (byte offset " +
                     std::to_string(at + 7) +
                     "): expected UTF-8 text, got a byte 0xC3 that is not valid UTF-8");
}

TEST(InputFiles, InvalidUtf8InAUrdfCommentIsRefused) {
  test::ConfigSandbox box;
  inject_into_urdf(box, "<!-- \xFF -->");
  expect_refused(box.path("srpar/run_open_loop.yaml"), "srpar.urdf",
                 "expected UTF-8 text, got a byte 0xFF that is not valid UTF-8");
}

TEST(InputText, EveryKindOfInvalidUtf8IsRefusedAndValidTextPasses) {
  // Overlong forms, UTF-16 surrogates, beyond U+10FFFF, a lone continuation byte, a sequence
  // cut short (also by the end of the text).
  for (const std::string bad : {"\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80",
                                "\xF5\x80\x80\x80", "\x80", "\xE2\x82", "a\xE2\x82x"}) {
    EXPECT_THROW(check_input_text("ok: 1\n" + bad, "t.yaml"), ConfigError) << bad;
  }
  EXPECT_NO_THROW(
      check_input_text("name: J\xC3\xBCrgen \xE2\x82\xAC \xF0\x9F\x98\x80\n", "t.yaml"));
  try {
    check_input_text("a: \xE2\x82\xAC\n\xE2\x82\xAC x\xFF", "t.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    // Columns count characters, the offset bytes.
    EXPECT_NE(std::string(e.what()).find("t.yaml: line 2, column 4 (byte offset 12)"),
              std::string::npos)
        << e.what();
  }
}

TEST(InputFiles, AShallowUrdfStillLoads) {
  // The depth scan does not refuse what the shipped files do (comments, declarations, closing
  // and self-closing tags).
  test::ConfigSandbox box;
  EXPECT_NO_THROW(load_run_config(box.path("srpar/run_open_loop.yaml")));
  EXPECT_NO_THROW(load_run_config(box.path("fourbythree/run_default.yaml")));
}

struct BadUrl {
  const char* url;
  const char* says;
};

class TelemetryUrl : public ::testing::TestWithParam<BadUrl> {};

TEST_P(TelemetryUrl, IsRefusedAtLoad) {
  test::ConfigSandbox box;
  box.replace("srpar/run_default.yaml", "\"file://../../build/seactl_run.lcmlog?mode=w\"",
              std::string("\"") + GetParam().url + "\"");
  expect_refused(box.path("srpar/run_default.yaml"), "run_default.yaml", GetParam().says,
                 "telemetry.url");
}

INSTANTIATE_TEST_SUITE_P(
    Bad, TelemetryUrl,
    ::testing::Values(BadUrl{"file:///dev/full?mode=w", "not a directory, device or FIFO"},
                      BadUrl{"file://build/x.lcmlog?mode=r", "mode=w"},
                      BadUrl{"file://build/x.lcmlog", "mode=w"},
                      BadUrl{"udpm://999.1.2.3:7667", "multicast group"},
                      BadUrl{"udpm://127.0.0.1:7667", "multicast group"},
                      BadUrl{"udpm://239.255.76.67:0", "multicast group"},
                      BadUrl{"udpm://239.255.76.67:7667?ttl=999", "multicast group"},
                      BadUrl{"udpm://239.255.76.67", "multicast group"},
                      BadUrl{"tcp://x", "an LCM URL"}),
    [](const auto& p) { return "case" + std::to_string(p.index); });

TEST(TelemetryUrlGains, TheRunsOwnGainTableCannotBeItsLog) {
  // file://config/srpar/gains_rrdmjls_rig.yaml?mode=w would overwrite the table the run reads.
  test::ConfigSandbox box;
  const std::string gains = box.path("srpar/gains_rrdmjls_rig.yaml").string();
  box.replace("srpar/run_default.yaml", "\"file://../../build/seactl_run.lcmlog?mode=w\"",
              "\"file://" + gains + "?mode=w\"");
  expect_refused(box.path("srpar/run_default.yaml"), "run_default.yaml",
                 "not one of the run's input files", "telemetry.url");
}

TEST(TelemetryUrlGains, AChannelPrefixLcmWouldRefuseIsRefusedAtLoad) {
  test::ConfigSandbox box;
  box.replace("srpar/run_default.yaml", "channel_prefix: SEACTL_",
              "channel_prefix: " + std::string(60, 'A'));
  expect_refused(box.path("srpar/run_default.yaml"), "run_default.yaml", "at most 57 characters",
                 "telemetry.channel_prefix");
}

TEST(TelemetryUrlGains, ADurationBeyondThirtyDaysIsRefused) {
  test::ConfigSandbox box;
  box.replace("srpar/run_default.yaml", "duration: 10.0", "duration: 1e308");
  expect_refused(box.path("srpar/run_default.yaml"), "run_default.yaml", "2592000",
                 "loop.duration");
}

}  // namespace
}  // namespace seactl::config
