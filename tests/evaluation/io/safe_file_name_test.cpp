// safe_file_name: the one helper for file and folder names made from input (io/text_tools.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "evaluation/io/text_tools.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

TEST(SafeFileName, KeepsOrdinaryNames) {
  for (const std::string name : {"follow_leader", "crossing_135", "flow.0.1", "ped-3", "v1.2"}) EXPECT_EQ(safe_file_name(name), name);
}

TEST(SafeFileName, EncodesWhatWouldLeaveTheFolder) {
  EXPECT_EQ(safe_file_name("/tmp/victim"), "_tmp_victim");
  EXPECT_EQ(safe_file_name("../../x"), "_._.._x");
  EXPECT_EQ(safe_file_name(".."), "_.");
  EXPECT_EQ(safe_file_name("."), "_");
  EXPECT_EQ(safe_file_name(".hidden"), "_hidden");
  EXPECT_EQ(safe_file_name("a\\b"), "a_b");
  EXPECT_EQ(safe_file_name("a\nb\tc\x01"), "a_b_c_");
  EXPECT_EQ(safe_file_name("caf\xc3\xa9 bar"), "caf___bar");
  EXPECT_EQ(safe_file_name(""), "_");
  EXPECT_EQ(safe_file_name(std::string("a\0b", 3)), "a_b");
  // Whatever the input, the result is one component that stays in the folder.
  for (const std::string hostile : {"/", "//", "../", "./.", "a/../../b", "\x7f", "-", "~"}) {
    const fs::path p = fs::path("out") / safe_file_name(hostile);
    EXPECT_EQ(p.parent_path(), fs::path("out")) << hostile;
    EXPECT_NE(p.filename(), fs::path("..")) << hostile;
    EXPECT_NE(safe_file_name(hostile).front(), '.') << hostile;
  }
}

TEST(SafeFileName, LongNamesAreCutAndStayDistinct) {
  const std::string a(300, 'a'), b = std::string(299, 'a') + "b";
  const std::string sa = safe_file_name(a), sb = safe_file_name(b);
  EXPECT_EQ(sa.size(), kMaxFileNameBytes);
  EXPECT_EQ(sb.size(), kMaxFileNameBytes);
  EXPECT_NE(sa, sb);
  EXPECT_EQ(sa.substr(0, kMaxFileNameBytes - 17), std::string(kMaxFileNameBytes - 17, 'a'));
  EXPECT_EQ(sa.substr(kMaxFileNameBytes - 17), "-" + fnv1a_hex(a));
  EXPECT_EQ(safe_file_name(sa), sa);  // a cut name is a safe name
  EXPECT_LE(("speed_" + sa + ".png").size(), 255u);
  EXPECT_EQ(safe_file_name(std::string(kMaxFileNameBytes, 'x')), std::string(kMaxFileNameBytes, 'x'));
  EXPECT_EQ(safe_file_name("abcdefghij", 30).size(), 10u);
  EXPECT_EQ(safe_file_name(std::string(40, 'z'), 30).size(), 30u);
}

}  // namespace
}  // namespace pgt::eval
