// "evt3" codec (Prophesee EVT 3.0): little-endian 16-bit words, type in bits 12-15. The stream is
// stateful (row, vector base, time are sent only when they change), so the decoder keeps that
// state across decode() calls: a .raw file may be fed in any chunking of whole words.

#include <fmt/format.h>

#include <bit>

#include "codec_impl.hpp"

namespace evrace::events::detail {
namespace {

enum Evt3Type : uint16_t {
  kAddrY = 0x0,
  kAddrX = 0x2,
  kVectBaseX = 0x3,
  kVect12 = 0x4,
  kVect8 = 0x5,
  kTimeLow = 0x6,
  kContinued4 = 0x7,
  kTimeHigh = 0x8,
  kPadding = 0x9,  // seen on Lucid Vision cameras; carries nothing
  kExtTrigger = 0xA,
  kOthers = 0xE,
  kContinued12 = 0xF,
};

constexpr uint32_t kEvt3MaxCoord = 2048;       // 11-bit addresses
constexpr uint64_t kLoopUs = uint64_t{1} << 24;  // TIME_HIGH|TIME_LOW is 24 bits of us
// TIME_HIGH may step back a little without a real wrap (event_camera_codecs uses the same
// margin: 10 periods of 4096 us); a larger step back is a wrap of the 24-bit counter.
constexpr uint16_t kWrapMarginPeriods = 10;
constexpr uint64_t kEncoderStepPeriods = 2048;  // < half the 4096-period loop: unambiguous

uint16_t word(uint16_t type, uint32_t payload) {
  return static_cast<uint16_t>((type << 12) | (payload & 0xFFF));
}

class Evt3Decoder final : public PacketDecoder {
 public:
  explicit Evt3Decoder(Resolution resolution)
      : max_x_(resolution.known() ? resolution.width : kEvt3MaxCoord),
        max_y_(resolution.known() ? resolution.height : kEvt3MaxCoord) {}

  DecodeStats decode(std::span<const uint8_t> payload, uint64_t /*time_base_ns*/,
                     std::vector<Event>& out) override {
    DecodeStats stats;
    const size_t words = payload.size() / 2;
    if (payload.size() % 2 != 0) stats.bad_words += 1;  // payloads are whole words
    out.reserve(out.size() + words);
    const size_t first_size = out.size();
    const uint8_t* p = payload.data();
    for (size_t i = 0; i < words; ++i, p += 2) {
      const uint16_t w = load_le16(p);
      const uint16_t v = w & 0xFFF;
      switch (w >> 12) {
        case kAddrY:
          s_.y = v & 0x7FF;  // bit 11 is the master/slave system type
          s_.have_y = true;
          break;
        case kAddrX:
          emit(static_cast<uint32_t>(v & 0x7FF), static_cast<uint8_t>(v >> 11), stats, out);
          break;
        case kVectBaseX:
          s_.base_x = v & 0x7FF;
          s_.vect_p = static_cast<uint8_t>(v >> 11);
          s_.have_base = true;
          break;
        case kVect12:
          emit_vector(v, 12, stats, out);
          break;
        case kVect8:
          emit_vector(v & 0xFF, 8, stats, out);
          break;
        case kTimeLow:
          s_.time_low = v;
          update_time();
          break;
        case kTimeHigh:
          on_time_high(v);
          break;
        case kExtTrigger:
          ++stats.triggers;
          if (s_.have_time && triggers_ != nullptr) {
            triggers_->push_back(TriggerEvent{s_.t_ns, static_cast<uint8_t>((v >> 8) & 0xF),
                                              static_cast<uint8_t>(v & 1)});
          }
          break;
        case kOthers:       // monitoring sub-types; their data follows in CONTINUED words
        case kContinued4:
        case kContinued12:
        case kPadding:
          break;
        default:  // 0x1, 0xB, 0xC, 0xD are not defined by EVT 3.0
          ++stats.bad_words;
          break;
      }
    }
    stats.events = out.size() - first_size;
    return stats;
  }

  void reset() override { s_ = StreamState{}; }

 private:
  void on_time_high(uint16_t high) {
    if (s_.have_time && high < s_.last_high && s_.last_high - high > kWrapMarginPeriods) {
      s_.loop_base_us += kLoopUs;
    }
    s_.last_high = high;
    // A TIME_HIGH starts a new 4096 us period; the sensor sends TIME_LOW before the next event.
    s_.time_low = 0;
    s_.have_time = true;
    update_time();
  }

  void update_time() {
    if (!s_.have_time) return;  // TIME_LOW before any TIME_HIGH: time still unknown
    const uint64_t t_us = s_.loop_base_us | (uint64_t{s_.last_high} << 12) | s_.time_low;
    s_.t_ns = static_cast<int64_t>(t_us * 1000);
    // Events whose time is below what the stream already reached are dropped (counted), so
    // that a corrupt or regressing time word never produces out-of-order output.
    s_.backwards = s_.t_ns < s_.max_t_ns;
    if (!s_.backwards) s_.max_t_ns = s_.t_ns;
  }

  // True when an event at the current state may be emitted; counts the reason otherwise.
  bool state_ok(uint64_t n, DecodeStats& stats) const {
    if (!s_.have_time) {
      stats.no_time += n;
      return false;
    }
    if (!s_.have_y) {  // stream joined after its ADDR_Y: the row is unknown
      stats.bad_words += 1;
      return false;
    }
    if (s_.backwards) {
      stats.time_backwards += n;
      return false;
    }
    return true;
  }

  void emit(uint32_t x, uint8_t p, DecodeStats& stats, std::vector<Event>& out) {
    if (!state_ok(1, stats)) return;
    if (x >= max_x_ || s_.y >= max_y_) {
      ++stats.out_of_range;
      return;
    }
    out.push_back(Event{s_.t_ns, static_cast<uint16_t>(x), s_.y, p});
  }

  void emit_vector(uint32_t mask, uint32_t width, DecodeStats& stats, std::vector<Event>& out) {
    if (!s_.have_base) {  // a vector without its VECT_BASE_X: the columns are unknown
      ++stats.bad_words;
      return;
    }
    const uint32_t base = s_.base_x;
    s_.base_x += width;
    if (mask == 0 || !state_ok(static_cast<uint64_t>(std::popcount(mask)), stats)) return;
    const bool row_ok = s_.y < max_y_;
    while (mask != 0) {
      const uint32_t x = base + static_cast<uint32_t>(std::countr_zero(mask));
      mask &= mask - 1;
      if (!row_ok || x >= max_x_) {
        ++stats.out_of_range;
        continue;
      }
      out.push_back(Event{s_.t_ns, static_cast<uint16_t>(x), s_.y, s_.vect_p});
    }
  }

  // Everything carried from one decode() call to the next.
  struct StreamState {
    uint16_t y = 0;
    bool have_y = false;
    uint32_t base_x = 0;
    uint8_t vect_p = 0;
    bool have_base = false;
    uint16_t last_high = 0;
    uint16_t time_low = 0;
    uint64_t loop_base_us = 0;  // wraps of the 24-bit time counter, in us
    bool have_time = false;
    bool backwards = false;
    int64_t t_ns = 0;
    int64_t max_t_ns = 0;  // highest time the stream has reached
  };

  uint32_t max_x_;
  uint32_t max_y_;
  StreamState s_;
};

// Emits, per packet: TIME_HIGH + TIME_LOW first (a late subscriber can start at any packet),
// ADDR_Y when the row changes, and per event ADDR_X, or VECT_BASE_X + VECT_12 for a run of at
// least three consecutive events on one row, time and polarity with increasing x within 12 px.
class Evt3Encoder final : public PacketEncoder {
 public:
  uint64_t encode(std::span<const Event> events, std::vector<uint8_t>& payload) override {
    words_.clear();
    words_.reserve(events.size() + 8);
    bool packet_time = false;
    uint64_t high = 0;  // absolute TIME_HIGH period of the packet's current time
    uint16_t low = 0;
    bool row_known = false;
    uint16_t row = 0;
    for (size_t i = 0; i < events.size();) {
      const Event& e = events[i];
      check_event(e, i);
      const uint64_t t_us = static_cast<uint64_t>(e.t_ns / 1000);  // evt3 carries us: floor
      const uint64_t e_high = t_us >> 12;
      const auto e_low = static_cast<uint16_t>(t_us & 0xFFF);
      if (!packet_time || e_high != high) {
        emit_time_high(e_high);
        words_.push_back(word(kTimeLow, e_low));
        packet_time = true;
        high = e_high;
        low = e_low;
      } else if (e_low != low) {
        words_.push_back(word(kTimeLow, e_low));
        low = e_low;
      }
      if (!row_known || e.y != row) {
        words_.push_back(word(kAddrY, e.y));
        row = e.y;
        row_known = true;
      }
      const size_t run = vector_run(events, i, t_us);
      if (run >= 3) {
        uint32_t mask = 0;
        for (size_t j = i; j < i + run; ++j) mask |= 1U << (events[j].x - e.x);
        words_.push_back(word(kVectBaseX, e.x | (uint32_t{e.p} << 11)));
        words_.push_back(word(kVect12, mask));
        for (size_t j = i + 1; j < i + run; ++j) check_event(events[j], j);
        i += run;
      } else {
        words_.push_back(word(kAddrX, e.x | (uint32_t{e.p} << 11)));
        i += 1;
      }
    }
    payload.resize(words_.size() * 2);
    for (size_t k = 0; k < words_.size(); ++k) store_le16(payload.data() + 2 * k, words_[k]);
    return events.empty() ? 0 : static_cast<uint64_t>(events.front().t_ns);
  }

  void reset() override {
    have_stream_time_ = false;
    last_t_ns_ = 0;
    have_high_ = false;
    last_high_ = 0;
  }

 private:
  void check_event(const Event& e, size_t i) {
    if (e.t_ns < 0) {
      throw FormatError(fmt::format("evt3 encoder: event {} has negative time {} ns", i, e.t_ns));
    }
    if (have_stream_time_ && e.t_ns < last_t_ns_) {
      throw FormatError(fmt::format(
          "evt3 encoder: time goes backwards at event {}: {} ns after {} ns (reset() starts a "
          "new stream)", i, e.t_ns, last_t_ns_));
    }
    if (e.x >= kEvt3MaxCoord || e.y >= kEvt3MaxCoord) {
      throw FormatError(fmt::format(
          "evt3 encoder: event {} at x = {}, y = {} does not fit 11 bits (max 2047)", i, e.x, e.y));
    }
    if (e.p > 1) {
      throw FormatError(fmt::format("evt3 encoder: event {} has polarity {}, not 0/1", i, e.p));
    }
    have_stream_time_ = true;
    last_t_ns_ = e.t_ns;
  }

  // TIME_HIGH words that let a decoder count every 24-bit wrap: a forward jump of more than
  // half the loop is sent as several steps.
  void emit_time_high(uint64_t target) {
    if (have_high_ && target > last_high_) {
      while (target - last_high_ > kEncoderStepPeriods) {
        last_high_ += kEncoderStepPeriods;
        words_.push_back(word(kTimeHigh, static_cast<uint32_t>(last_high_ & 0xFFF)));
      }
    }
    words_.push_back(word(kTimeHigh, static_cast<uint32_t>(target & 0xFFF)));
    last_high_ = target;
    have_high_ = true;
  }

  // Length of the run starting at i that one VECT_12 can carry.
  static size_t vector_run(std::span<const Event> events, size_t i, uint64_t t_us) {
    const Event& first = events[i];
    size_t j = i + 1;
    while (j < events.size()) {
      const Event& e = events[j];
      if (e.y != first.y || e.p != first.p || e.x <= events[j - 1].x || e.x - first.x >= 12 ||
          e.t_ns < 0 || static_cast<uint64_t>(e.t_ns / 1000) != t_us) {
        break;
      }
      ++j;
    }
    return j - i;
  }

  std::vector<uint16_t> words_;
  bool have_stream_time_ = false;
  int64_t last_t_ns_ = 0;
  bool have_high_ = false;
  uint64_t last_high_ = 0;
};

}  // namespace

std::unique_ptr<PacketDecoder> make_evt3_decoder(Resolution resolution) {
  return std::make_unique<Evt3Decoder>(resolution);
}

std::unique_ptr<PacketEncoder> make_evt3_encoder() { return std::make_unique<Evt3Encoder>(); }

}  // namespace evrace::events::detail
