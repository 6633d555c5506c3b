// CSV fields (apps/src/core/csv.h): a field is quoted only when it must be, a quote inside is
// doubled, and the reader gives back what the writer wrote, refusing unbalanced quoting.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/csv.h"

using octoclear::apps::csvField;
using octoclear::apps::splitCsvLine;

TEST(Csv, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(csvField("ngr"), "ngr");
  EXPECT_EQ(csvField(""), "");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
}

TEST(Csv, SplitsWhatTheWriterWrote) {
  const std::vector<std::string> in{"ngr", "", "a,b", "say \"hi\"", "x"};
  std::string line;
  for (std::size_t i = 0; i < in.size(); ++i) line += (i ? "," : "") + csvField(in[i]);
  std::vector<std::string> out{"left over"};
  ASSERT_TRUE(splitCsvLine(line, out));
  EXPECT_EQ(out, in);
}

TEST(Csv, EmptyFieldsAndUnbalancedQuotes) {
  std::vector<std::string> f;
  ASSERT_TRUE(splitCsvLine(",,", f));
  EXPECT_EQ(f, (std::vector<std::string>{"", "", ""}));
  EXPECT_FALSE(splitCsvLine("a,\"b,c", f));
}
