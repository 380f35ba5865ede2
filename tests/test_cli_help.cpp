// `canopy help`, `canopy COMMAND --help`, `--version`, did-you-mean and the exit status of usage
// errors. The help is checked against the option table (tools/options/option_table.h): every row
// of a command appears in its help with its range and default, every option the help lists is
// accepted by that command's parser, and the README's option tables are the table's too.
#include <gtest/gtest.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "engine/frame/tunables.h"
#include "help.h"
#include "option_table.h"
#include "support/cli_errors.h"
#include "support/test_support.h"
#ifdef CANOPY_TEST_VIEWER
#include "view_option_table.h"
#endif

using namespace canopy;
using namespace canopy::test;

namespace {

struct CommandTable {
    std::string name;
    const cli::OptionSections* sections;
    bool renders; ///< takes the frame options (and so every tunable)
};

std::vector<CommandTable> commands() {
    std::vector<CommandTable> c = {{"render", cli::toolOptions("render"), true},
                                   {"record", cli::toolOptions("record"), true},
                                   {"bench", cli::toolOptions("bench"), true},
                                   {"compare", cli::toolOptions("compare"), false},
                                   {"info", cli::toolOptions("info"), false}};
#ifdef CANOPY_TEST_VIEWER
    c.push_back({"view", &viewer::viewOptionSections(), true});
#endif
    return c;
}

/// The options a help text lists: (flag, value) of each line "  --name VALUE   help".
std::vector<std::pair<std::string, std::string>> helpOptions(const std::string& help) {
    std::vector<std::pair<std::string, std::string>> options;
    std::istringstream in(help);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("  -", 0) != 0) continue;
        std::string synopsis = line.substr(2, line.find("  ", 2) == std::string::npos ? std::string::npos : line.find("  ", 2) - 2);
        size_t space = synopsis.find(' ');
        options.push_back({synopsis.substr(0, space), space == std::string::npos ? "" : synopsis.substr(space + 1)});
    }
    return options;
}

std::string shellQuoted(const std::string& s) { return "'" + s + "'"; }

TEST(CliHelp, EveryCommandsHelpListsEveryRowOfItsTable) {
    for (const CommandTable& c : commands()) {
        SCOPED_TRACE(c.name);
        CommandResult help = runCanopy(c.name + " --help");
        ASSERT_EQ(help.exitCode, 0) << help.err;
        EXPECT_EQ(help.err, "");
        EXPECT_EQ(help.out.rfind("usage: canopy " + c.name, 0), 0u) << help.out;
        EXPECT_EQ(runCanopy(c.name + " -h").out, help.out);
        EXPECT_EQ(runCanopy("help " + c.name).out, help.out);
        std::set<std::string> listed;
        for (auto& [flag, value] : helpOptions(help.out)) EXPECT_TRUE(listed.insert(flag).second) << flag << " listed twice";
        std::set<std::string> rows;
        for (const cli::OptionRow* row : cli::allRows(*c.sections)) {
            rows.insert(cli::optionFlag(row->name));
            const std::string line = "\n  " + cli::optionSynopsis(*row);
            EXPECT_TRUE(help.out.find(line + " ") != std::string::npos || help.out.find(line + "\n") != std::string::npos)
                << cli::optionSynopsis(*row) << " is not in the help:\n" << help.out;
            // Its range and default, where the row has them, as the help writes them (the help
            // may wrap a line: compare with the whitespace collapsed).
            std::string flat = std::regex_replace(help.out, std::regex("\\s+"), " ");
            std::string extra = cli::rangeAndDefault(*row);
            if (!extra.empty()) {
                EXPECT_NE(flat.find("(" + extra + ")"), std::string::npos) << row->name << ": " << extra;
            }
        }
        EXPECT_EQ(listed, rows) << "the help lists exactly the table's options";
        for (const Tunable& t : tunableTable()) {
            if (c.renders) {
                EXPECT_TRUE(listed.count("--" + std::string(t.name))) << "tunable --" << t.name << " is not in the help";
            }
        }
    }
}

// The parser of each command accepts every option its help lists: with three positional
// arguments (too many for every command) the command stops at a usage error that is never
// "unknown option"; an option the table lacks is one.
TEST(CliHelp, EveryOptionTheHelpListsIsAccepted) {
    unsetenv("DISPLAY"); // `canopy view` stops at its arguments, but never opens a window here
    unsetenv("WAYLAND_DISPLAY");
    for (const CommandTable& c : commands()) {
        SCOPED_TRACE(c.name);
        const std::string base = c.name + " p1 p2 p3 ";
        CommandResult unknown = runCanopy(base + "--no-such-option 1");
        EXPECT_EQ(unknown.exitCode, 2) << unknown.err;
        EXPECT_NE(unknown.err.find("unknown option --no-such-option"), std::string::npos) << unknown.err;
        auto options = helpOptions(runCanopy(c.name + " --help").out);
        ASSERT_GE(options.size(), 2u);
        for (auto& [flag, value] : options) {
            CommandResult r = runCanopy(base + flag + (value.empty() ? "" : " " + shellQuoted(value)));
            EXPECT_EQ(r.exitCode, 2) << flag << " " << value << ": " << r.err;
            EXPECT_EQ(r.err.find("unknown option"), std::string::npos) << flag << ": " << r.err;
            EXPECT_EQ(lineCount(r.err), 1) << r.err;
        }
    }
}

TEST(CliHelp, TopLevelHelpListsTheCommandsAndTheExitStatus) {
    for (const char* args : {"help", "--help", "-h"}) {
        CommandResult r = runCanopy(args);
        ASSERT_EQ(r.exitCode, 0) << args;
        for (const CommandTable& c : commands()) EXPECT_NE(r.out.find("\n  " + c.name + " "), std::string::npos) << c.name;
        EXPECT_NE(r.out.find("2 a usage error"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("canopy help [COMMAND]"), std::string::npos);
    }
    CommandResult none = runCanopy("");
    EXPECT_EQ(none.exitCode, 2);
    EXPECT_NE(none.err.find("usage: canopy COMMAND"), std::string::npos);
}

TEST(CliHelp, VersionIsTheProjectsVersion) {
    std::ifstream cmake(sourcePath("CMakeLists.txt"));
    std::string text((std::istreambuf_iterator<char>(cmake)), std::istreambuf_iterator<char>());
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex("project\\(canopy VERSION ([0-9.]+)")));
    for (const char* args : {"--version", "version"}) {
        CommandResult r = runCanopy(args);
        ASSERT_EQ(r.exitCode, 0);
        EXPECT_TRUE(std::regex_match(r.out, std::regex("canopy " + std::regex_replace(m[1].str(), std::regex("\\."), "\\.") +
                                                       "( \\(git [0-9a-f]{7,40}\\))?\n")))
            << r.out;
    }
}

TEST(CliHelp, DidYouMean) {
    CommandResult rendr = runCanopy("rendr x.gltf");
    EXPECT_EQ(rendr.exitCode, 2);
    EXPECT_EQ(lineCount(rendr.err), 1) << rendr.err;
    EXPECT_NE(rendr.err.find("unknown command 'rendr' (did you mean 'render'?)"), std::string::npos) << rendr.err;
    CommandResult help = runCanopy("help bnech");
    EXPECT_EQ(help.exitCode, 2);
    EXPECT_NE(help.err.find("did you mean 'bench'?"), std::string::npos) << help.err;
    CommandResult far = runCanopy("paint");
    EXPECT_EQ(far.exitCode, 2);
    EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << "nothing near 'paint': " << far.err;

    const std::string cornell = sourcePath("assets/cornell_box.gltf");
    for (auto [args, want] : std::vector<std::pair<std::string, std::string>>{
             {"render " + cornell + " -o x.png --widht 8", "unknown option --widht (did you mean --width?)"},
             {"render " + cornell + " -o x.png --treelet-dept 2", "(did you mean --treelet-depth?)"},
             {"bench soup:8 --tonemap-x aces", "(did you mean --tonemap?)"},
             {"compare a.png b.png --jsn", "(did you mean --json?)"},
             {"record " + cornell + " --frams 2 -o d/", "(did you mean --frames?)"},
             {"bench soup:8 --sweep treelet-dept=1,2", "did you mean treelet-depth?"}}) {
        expectUsageError(args, want);
    }
    CommandResult none = runCanopy("render " + cornell + " -o x.png --frobnicate 1");
    EXPECT_EQ(none.err.find("did you mean"), std::string::npos) << none.err;
}

// Exit 2 for every usage error, in every command, and the command named once ("canopy render:
// expected one SCENE", not "canopy render: render: ...").
TEST(CliHelp, UsageErrorsExitTwoAndNameTheCommandOnce) {
    const std::string cornell = sourcePath("assets/cornell_box.gltf");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"render", ""},
        {"render", cornell},
        {"render", cornell + " -o x.png --width 0"},
        {"render", cornell + " -o x.jpg"},
        {"record", cornell + " -o d/"},
        {"record", cornell + " --frames 2"},
        {"bench", ""},
        {"bench", "soup:8 --frames 0"},
        {"bench", "soup:8 --sweep"},
        {"compare", "a.png"},
        {"compare", "a.png b.hdr"},
        {"compare", "a.png b.png --tolerance -1"},
        {"info", ""},
        {"info", cornell + " --time -1"},
#ifdef CANOPY_TEST_VIEWER
        {"view", cornell + " --frames 0"},
        {"view", cornell + " " + cornell},
        {"view", cornell + " -o x.png"},
#endif
    };
    unsetenv("DISPLAY");
    for (auto& [command, args] : cases) {
        CommandResult r = runCanopy(command + " " + args);
        EXPECT_EQ(r.exitCode, 2) << command << " " << args << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        const std::string prefix = "canopy " + command + ": ";
        ASSERT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
        EXPECT_EQ(r.err.find(command + ":", prefix.size()), std::string::npos) << "the command named twice: " << r.err;
    }
}

// README.md's option tables are `canopy help --markdown NAME` verbatim (tools/readme_options.sh
// writes them), one for the frame options and one for every command's own.
TEST(CliHelp, ReadmeOptionTablesAreTheTables) {
    std::ifstream f(sourcePath("README.md"));
    std::string readme((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::set<std::string> found;
    const std::string open = "<!-- canopy help --markdown ", close = "<!-- end of generated options -->";
    for (size_t at = readme.find(open); at != std::string::npos; at = readme.find(open, at + 1)) {
        const size_t nameEnd = readme.find(" -->\n", at);
        const size_t end = readme.find(close, at);
        ASSERT_NE(nameEnd, std::string::npos);
        ASSERT_NE(end, std::string::npos) << "a generated table without its end marker";
        const std::string name = readme.substr(at + open.size(), nameEnd - at - open.size());
        const std::string table = readme.substr(nameEnd + 5, end - nameEnd - 5);
        SCOPED_TRACE(name);
        found.insert(name);
        CommandResult r = runCanopy("help --markdown " + name);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(table, r.out) << "README.md's table of " << name << " is not the option table's: run tools/readme_options.sh";
    }
    std::set<std::string> want{"frame"};
    for (const CommandTable& c : commands()) want.insert(c.name);
#ifndef CANOPY_TEST_VIEWER
    found.erase("view");
#endif
    EXPECT_EQ(found, want);
}

} // namespace
