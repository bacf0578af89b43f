// Internal: one function per rule family, each in its own file. Use rules.h from outside.
#pragma once

#include "mien/compiler/instances.h"
#include "mien/compiler/rules.h"

namespace mien::rules {

void CheckExclusiveAus(const RuleInput& input, Diagnostics& diagnostics);    // exclusive.cpp
void CheckOpposing(const RuleInput& input, Diagnostics& diagnostics);        // opposing.cpp
void CheckPlacement(const RuleInput& input, Diagnostics& diagnostics);       // placement.cpp
void CheckHold(const RuleInput& input, Diagnostics& diagnostics);            // hold.cpp
void CheckSaturation(const RuleInput& input, Diagnostics& diagnostics);      // saturation.cpp
void CheckUsuallyFollows(const RuleInput& input, Diagnostics& diagnostics);  // follows.cpp
void CheckSpeechMouth(const RuleInput& input, Diagnostics& diagnostics);     // speech.cpp

// Instance indices of one track sorted by start time.
std::vector<std::vector<size_t>> ByTrack(const std::vector<Instance>& instances);
// The longest instance (end - start) among `track`'s: bounds how far back a look-back must go.
double LongestInstance(const std::vector<Instance>& instances, const std::vector<size_t>& track);
// "smile" or "AU1+AU2": how messages name an instance.
const std::string& NameOf(const Instance& instance);
// Whether two channel sides can collide (None collides with everything).
bool SidesMeet(Side a, Side b);
// The value `inst` gives its channel `c` at time t: the same curve codegen emits.
inline double ChannelValueAt(const Instance& inst, const ChannelActivation& c, double t) {
  return EvaluateCurve(ChannelCurve(inst, c), t);
}

}  // namespace mien::rules
