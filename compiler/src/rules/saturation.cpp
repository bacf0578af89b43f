// W0506 au-saturation: overlapping instances whose intensities for one AU add up past 1 under the
// sum blend, where the timeline clips them to 1.
#include <algorithm>

#include <fmt/format.h>

#include "rules/rule_families.h"

namespace mien::rules {

void CheckSaturation(const RuleInput& input, Diagnostics& diagnostics) {
  // Under the max blend (the default) a channel never exceeds its strongest instance, so nothing
  // clips and there is nothing for the writer to act on; only the sum blend can saturate.
  if (input.settings.blend == Blend::Max) return;
  const auto& instances = input.instances;
  for (const auto& track : ByTrack(instances)) {
    double longest = LongestInstance(instances, track);
    for (size_t i = 0; i < track.size(); ++i) {
      const Instance& later = instances[track[i]];
      bool reported = false;
      for (size_t j = i; j-- > 0 && !reported;) {
        const Instance& earlier = instances[track[j]];
        if (later.start - earlier.start > longest) break;  // Sorted by start: nothing earlier overlaps.
        if (earlier.end <= later.start) continue;
        for (const ChannelActivation& a : later.channels) {
          for (const ChannelActivation& b : earlier.channels) {
            if (a.au != b.au || a.side != b.side || a.intensity + b.intensity <= 1.0 + 1e-9) continue;
            // The sum peaks where both are high: check the overlap's key times.
            double sum = 0;
            for (double t : {later.attack_peak, later.relax, earlier.attack_peak, earlier.relax}) {
              if (t < later.start || t > earlier.end) continue;
              sum = std::max(sum, ChannelValueAt(later, a, t) + ChannelValueAt(earlier, b, t));
            }
            if (sum <= 1.0 + 1e-9) continue;
            Diagnostic& d = diagnostics.Emit(
                DiagKind::AuSaturation, later.range,
                fmt::format(
                    "'{}' and '{}' together drive AU{}{} to {:.2f}, past full intensity; the {} blend keeps {:.2f}",
                    NameOf(later), NameOf(earlier), a.au,
                    a.side == Side::None ? "" : std::string("_") + SideSuffix(a.side), sum,
                    BlendName(input.settings.blend),
                    input.settings.blend == Blend::Max ? std::max(a.intensity, b.intensity) : 1.0));
            d.notes.push_back({earlier.range, fmt::format("'{}' is here", NameOf(earlier))});
            reported = true;
            break;
          }
          if (reported) break;
        }
      }
    }
  }
}

}  // namespace mien::rules
