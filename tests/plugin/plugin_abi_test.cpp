// The plugin ABI check: kPluginAbiVersion must move whenever the interface that plugins are
// compiled against changes, or a plugin built against the old headers is loaded into a program
// built against the new ones (and crashes, e.g. through a changed Backend vtable). The interface
// is every reconplan header reachable from the roots below; core/reconplan/plugin/plugin_abi.txt
// records the version and a hash of those headers (comments and layout ignored), and this test
// fails when they disagree.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reconplan/plugin/plugin.h"

namespace reconplan {
namespace {

namespace fs = std::filesystem;

const fs::path kCoreDir = fs::path(RECONPLAN_SOURCE_DIR) / "core";
const char* const kRecordName = "core/reconplan/plugin/plugin_abi.txt";
const fs::path kRecordFile = fs::path(RECONPLAN_SOURCE_DIR) / kRecordName;
/// The headers that define what crosses the plugin boundary (manifests, the four plugin kinds and
/// the base class backends derive from); everything they include is part of it too.
const char* const kInterfaceRoots[] = {"reconplan/plugin/plugin.h", "reconplan/engine/backend_base.h",
                                       "reconplan/engine/heuristic.h", "reconplan/optimize/optimizer.h",
                                       "reconplan/tour/tour_solver.h"};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// The header's tokens without comments, separated by single spaces: editing a comment or the
/// layout changes nothing, editing code (string literals included) does.
std::string normalized(const std::string& text) {
  std::string out;
  bool pending_space = false;
  auto emit = [&](char c) {
    if (pending_space && !out.empty()) out += ' ';
    pending_space = false;
    out += c;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
      pending_space = true;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      i = end == std::string::npos ? text.size() : end + 1;
      pending_space = true;
    } else if (c == '"' || c == '\'') {
      emit(c);
      for (++i; i < text.size() && text[i] != c; ++i) {
        out += text[i];
        if (text[i] == '\\' && i + 1 < text.size()) out += text[++i];
      }
      if (i < text.size()) out += c;
    } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\\') {
      pending_space = true;  // a line continuation is layout too
    } else {
      emit(c);
    }
  }
  return out;
}

/// The interface headers: the roots and every "reconplan/..." header they include, transitively.
std::set<std::string> interface_headers() {
  std::set<std::string> found;
  std::vector<std::string> pending(std::begin(kInterfaceRoots), std::end(kInterfaceRoots));
  while (!pending.empty()) {
    const std::string header = pending.back();
    pending.pop_back();
    if (!found.insert(header).second) continue;
    std::istringstream lines(read_file(kCoreDir / header));
    for (std::string line; std::getline(lines, line);) {
      const std::string directive = "#include \"reconplan/";
      const std::size_t at = line.find(directive);
      if (at == std::string::npos) continue;
      const std::size_t begin = at + directive.size() - std::string("reconplan/").size();
      const std::size_t end = line.find('"', begin);
      if (end != std::string::npos) pending.push_back(line.substr(begin, end - begin));
    }
  }
  return found;
}

/// 64-bit FNV-1a of each header's path and normalized text, in path order.
std::string interface_hash(const std::set<std::string>& headers) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
    h = (h ^ 0xff) * 0x100000001b3ull;  // separator
  };
  for (const std::string& header : headers) {
    mix(header);
    mix(normalized(read_file(kCoreDir / header)));
  }
  std::ostringstream out;
  out << std::hex << std::setw(16) << std::setfill('0') << h;
  return out.str();
}

struct AbiRecord {
  int version = -1;
  std::string hash;
};

AbiRecord read_record() {
  AbiRecord r;
  std::istringstream lines(read_file(kRecordFile));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "version") words >> r.version;
    if (key == "interface_hash") words >> r.hash;
  }
  return r;
}

TEST(PluginAbi, VersionMovesWithTheInterfaceHeaders) {
  const std::set<std::string> headers = interface_headers();
  const std::string hash = interface_hash(headers);
  const AbiRecord record = read_record();
  std::string list;
  for (const std::string& h : headers) list += "\n  core/" + h;
  if (record.version == kPluginAbiVersion && record.hash == hash) return;
  if (record.version == kPluginAbiVersion) {
    FAIL() << "the plugin interface headers changed but kPluginAbiVersion is still " << kPluginAbiVersion
           << ". If the change can break a plugin built against the old headers (a class layout, a "
              "virtual function, a manifest field, a type passed across the boundary), set "
              "kPluginAbiVersion in core/reconplan/plugin/plugin.h to "
           << kPluginAbiVersion + 1 << " and write\n  version " << kPluginAbiVersion + 1 << "\n  interface_hash "
           << hash << "\ninto " << kRecordName
           << "; if it cannot (a new inline helper, say), record the new hash under the same version. Headers:" << list;
  }
  FAIL() << kRecordName << " records version " << record.version << " but kPluginAbiVersion is "
         << kPluginAbiVersion << ": write\n  version " << kPluginAbiVersion << "\n  interface_hash " << hash
         << "\ninto it (the version moved; record the headers it was moved for). Headers:" << list;
}

TEST(PluginAbi, CommentsAndLayoutDoNotCountButCodeDoes) {
  const std::string a = "struct A {  // one\n  int x;  /* two */\n};\n";
  const std::string b = "struct A { // one, reworded\n\n    int x;\n};";
  const std::string c = "struct A {\n  long x;\n};\n";
  EXPECT_EQ(normalized(a), normalized(b));
  EXPECT_NE(normalized(a), normalized(c));
  EXPECT_NE(normalized("const char* s = \"a  // b\";"), normalized("const char* s = \"a // b\";"));
  EXPECT_EQ(normalized(a), "struct A { int x; };");
  // The interface reaches the backend base class and what it includes.
  const std::set<std::string> headers = interface_headers();
  EXPECT_TRUE(headers.count("reconplan/engine/backend.h"));
  EXPECT_TRUE(headers.count("reconplan/config/parameters.h"));
}

}  // namespace
}  // namespace reconplan
