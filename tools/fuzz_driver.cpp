// Native driver of scripts/fuzz.mjs: reads a list of cases ("chair PATH" or "avatar PATH", one a line),
// runs the core's chair analysis or avatar import on each file, and prints one JSON line per case
// {"case", "ok", "code", "ms"}. Built with the sanitizers (npm run test:sanitize builds it in
// build/sanitize), a memory error or undefined behaviour stops the process with the sanitizer's report;
// the script then names the case that was running (the line after the last one printed).
//   chairfit_fuzz_driver LIST
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "chairfit/avatar/avatar_import.h"
#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"

using namespace chairfit;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: chairfit_fuzz_driver LIST\n");
    return 2;
  }
  std::ifstream list(argv[1]);
  std::string line;
  for (int i = 0; std::getline(list, line); ++i) {
    std::istringstream words(line);
    std::string kind, path;
    words >> kind;
    std::getline(words >> std::ws, path);
    std::ifstream f(path, std::ios::binary);
    const std::vector<uint8_t> data{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
    const auto t0 = std::chrono::steady_clock::now();
    Status s;
    if (kind == "avatar") {
      Avatar avatar;
      s = importAvatar(data.data(), data.size(), {}, AvatarImportOptions{}, &avatar);
    } else {
      ChairAnalysis analysis;
      s = analyseChair(data.data(), data.size(), {}, ChairAnalysisOptions{}, &analysis);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const bool oneLine = s.message.find('\n') == std::string::npos;
    std::printf("{\"case\": %d, \"ok\": %s, \"code\": \"%s\", \"oneLine\": %s, \"ms\": %.2f}\n", i, s.ok() ? "true" : "false",
                statusCodeName(s.code), oneLine ? "true" : "false", ms);
    std::fflush(stdout);
  }
  return 0;
}
