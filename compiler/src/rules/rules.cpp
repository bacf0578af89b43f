#include "mien/compiler/rules.h"

#include <algorithm>

#include "rules/rule_families.h"

namespace mien {
namespace rules {

std::vector<std::vector<size_t>> ByTrack(const std::vector<Instance>& instances) {
  std::vector<std::vector<size_t>> tracks;
  for (size_t i = 0; i < instances.size(); ++i) {
    size_t t = static_cast<size_t>(instances[i].track);
    if (tracks.size() <= t) tracks.resize(t + 1);
    tracks[t].push_back(i);
  }
  for (auto& list : tracks) {
    std::stable_sort(list.begin(), list.end(),
                     [&](size_t a, size_t b) { return instances[a].start < instances[b].start; });
  }
  return tracks;
}

const std::string& NameOf(const Instance& instance) { return instance.item->label; }

double LongestInstance(const std::vector<Instance>& instances, const std::vector<size_t>& track) {
  double longest = 0;
  for (size_t i : track) longest = std::max(longest, instances[i].end - instances[i].start);
  return longest;
}

bool SidesMeet(Side a, Side b) { return a == Side::None || b == Side::None || a == b; }

}  // namespace rules

void CheckGrammar(const RuleInput& input, Diagnostics& diagnostics) {
  rules::CheckExclusiveAus(input, diagnostics);
  rules::CheckOpposing(input, diagnostics);
  rules::CheckPlacement(input, diagnostics);
  rules::CheckHold(input, diagnostics);
  rules::CheckSaturation(input, diagnostics);
  rules::CheckUsuallyFollows(input, diagnostics);
  rules::CheckSpeechMouth(input, diagnostics);
}

}  // namespace mien
