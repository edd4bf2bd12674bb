#include "evrace/core/params.hpp"
#include "evrace/recorder/player.hpp"

namespace evrace::recorder {

PlayerOptions load_player_options(core::ParamFile& f) {
  PlayerOptions o;
  f.get("rate", o.rate, core::Range{0.001, 1000});
  f.get("afap", o.afap);
  f.get("loop", o.loop);
  f.get("start_offset_s", o.start_offset_s, core::Range{0, 1e9});
  f.get("duration_s", o.duration_s, core::Range{0, 1e9});
  f.get("topics", o.topics);
  f.get("as_event_packet", o.as_event_packet);
  f.get("wait_for_matched_s", o.wait_for_matched_s, core::Range{0, 3600});
  f.finish();
  return o;
}

PlayerOptions load_player_options(const std::string& path, const std::vector<std::string>& overrides) {
  core::ParamFile f = path.empty() ? core::ParamFile::empty("player") : core::ParamFile::load(path, "player");
  f.apply_overrides(overrides);
  return load_player_options(f);
}

}  // namespace evrace::recorder
