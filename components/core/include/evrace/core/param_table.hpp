#pragma once
// A component's parameter table: each key declared once, with the struct field it fills, its unit,
// its range (numbers) or choices (strings) and a one-line description. The loader validates from
// the table (each entry calls ParamFile::get with its range or choices), and the shipped
// params/<node>.yaml and the README's parameter table are generated from it (`evrace params NODE`),
// so what is documented is what the loader accepts. Defaults stay in the struct's initialisers:
// the table reads them from a default-constructed Config.
//
//   core::ParamTable<DetectorConfig> t("detector", "header comment");
//   t.add("nms_iou", &DetectorConfig::nms_iou, "-", core::Range{0, 1}, "IoU above which ...");
//   t.add("plane_mode", &DetectorConfig::plane_mode, "", core::Choices{"pad", "resize"}, "...");
//   t.add("camera.width", core::member_path(&SimConfig::camera, &CameraConfig::width), "px", ...);
//   DetectorConfig c = t.load(file, &present);  // then file.finish() and the cross-key checks

#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "evrace/core/params.hpp"

namespace evrace::core {

using Choices = std::vector<std::string>;

// What the generators need of one entry (the non-template part, param_table.cpp).
struct ParamDoc {
  std::string key;  // dotted for nested maps: "synthetic.rate_eps"
  std::string unit;
  std::optional<Range> range;
  Choices choices;
  std::string description;
  // Not written as a value in the shipped file (a comment line instead): the model file supplies
  // it, and a value there would count as set explicitly. Loading still accepts the key.
  bool from_model = false;
  std::string default_text;  // the default as YAML, filled by the table
};

// ROS 2 params file: header comment, node, ros__parameters, nested maps (in entry order; a map's
// keys must be contiguous), each value with "# [unit] description; range lo..hi" beside it.
// `sections` describe map keys ("synthetic" -> "the embedded gate stream").
std::string params_yaml(std::string_view node, std::string_view header,
                        const std::vector<ParamDoc>& docs,
                        const std::vector<std::pair<std::string, std::string>>& sections);
// | key | default | unit | range | description |
std::string params_markdown(const std::vector<ParamDoc>& docs);

// Values as the YAML text that ParamFile reads back to the same value.
std::string param_value_text(double v);
std::string param_value_text(float v);
std::string param_value_text(const std::string& v);

template <typename T>
std::string param_value_text(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else {  // a std::vector of the above
    std::string out = "[";
    for (const auto& item : v) out += (out.size() > 1 ? ", " : "") + param_value_text(item);
    return out + "]";
  }
}

// A nested field for ParamTable::add: member_path(&SimConfig::camera, &CameraConfig::width).
template <typename Obj, typename Member, typename... Rest>
auto& member_of(Obj& obj, Member member, Rest... rest) {
  if constexpr (sizeof...(Rest) == 0) {
    return obj.*member;
  } else {
    return member_of(obj.*member, rest...);
  }
}
template <typename... Members>
auto member_path(Members... members) {
  return [=](auto& config) -> auto& { return member_of(config, members...); };
}

template <typename Config>
class ParamTable {
 public:
  class Entry {
   public:
    Entry& from_model() {
      doc_.from_model = true;
      return *this;
    }

   private:
    friend class ParamTable;
    ParamDoc doc_;
    std::function<bool(ParamFile&, Config&, const std::string& key)> read_;
    std::function<std::string(Config&)> show_;
  };

  // `header`: the comment on top of the generated file (lines without "#").
  explicit ParamTable(std::string node, std::string header = {})
      : node_(std::move(node)), header_(std::move(header)) {}

  // `field`: a member pointer (&Config::x), member_path(...) for a nested one, or a lambda
  // returning a reference to the field ([](Config& c) -> auto& { return c.nested.x; }). The
  // returned Entry& is valid until the next add.
  template <typename Field>
  Entry& add(std::string key, Field field, std::string unit, std::optional<Range> range,
             std::string description) {
    using T = FieldType<Field>;
    static_assert(!std::is_same_v<T, bool> && !std::is_same_v<T, std::string> &&
                      !std::is_same_v<T, std::vector<std::string>>,
                  "a range is for numbers; use the overload without one");
    return add_field(std::move(key), field, std::move(unit), range, {}, std::move(description));
  }
  template <typename Field>
  Entry& add(std::string key, Field field, std::string unit, Choices choices,
             std::string description) {
    static_assert(std::is_same_v<FieldType<Field>, std::string>, "choices are for strings");
    return add_field(std::move(key), field, std::move(unit), std::nullopt, std::move(choices),
                     std::move(description));
  }
  // No range or choices (bools, free text, lists of names).
  template <typename Field>
  Entry& add(std::string key, Field field, std::string unit, std::string description) {
    return add_field(std::move(key), field, std::move(unit), std::nullopt, {},
                     std::move(description));
  }
  // An enum field written as one of the names.
  template <typename Field, typename E>
  Entry& add_enum(std::string key, Field field, std::vector<std::pair<E, std::string>> names,
                  std::string description) {
    static_assert(std::is_same_v<FieldType<Field>, E>);
    Entry& e = add_doc(std::move(key), "", std::nullopt, {}, std::move(description));
    for (const auto& n : names) e.doc_.choices.push_back(n.second);
    const auto name_of = [names](E v) {
      for (const auto& n : names) {
        if (n.first == v) return n.second;
      }
      throw std::logic_error("param table: an enum value without a name");
    };
    e.read_ = [field, names, name_of, choices = e.doc_.choices](ParamFile& f, Config& c,
                                                                const std::string& k) {
      std::string text = name_of(std::invoke(field, c));
      if (!f.get(k, text, choices)) return false;
      for (const auto& n : names) {
        if (n.second == text) std::invoke(field, c) = n.first;
      }
      return true;
    };
    e.show_ = [field, name_of](Config& c) {
      return param_value_text(name_of(std::invoke(field, c)));
    };
    return e;
  }
  // A comment beside a nested map's key in the YAML ("synthetic" -> "source: synthetic").
  ParamTable& section(std::string prefix, std::string description) {
    sections_.emplace_back(std::move(prefix), std::move(description));
    return *this;
  }

  // Reads every present key into `config` (absent keys keep its values) with the entry's range or
  // choices; records the present keys. The caller then calls finish() and its cross-key checks.
  void read(ParamFile& file, Config& config, std::set<std::string>* present = nullptr) const {
    for (const Entry& e : entries_) {
      if (e.read_(file, config, e.doc_.key) && present != nullptr) present->insert(e.doc_.key);
    }
  }
  Config load(ParamFile& file, std::set<std::string>* present = nullptr) const {
    Config config{};
    read(file, config, present);
    return config;
  }
  // A node's whole loader: every key, finish() (unknown keys are errors), then `check` (the
  // cross-key rules); a std::invalid_argument from it becomes a ParamError naming the source.
  template <typename Check>
  Config load_checked(ParamFile& file, Check check) const {
    Config config = load(file);
    file.finish();
    try {
      check(config);
    } catch (const std::invalid_argument& e) {
      throw ParamError(file.source() + ": " + e.what());
    }
    return config;
  }

  // The entries with the defaults of a default-constructed Config.
  std::vector<ParamDoc> docs() const {
    Config defaults{};
    std::vector<ParamDoc> out;
    for (const Entry& e : entries_) {
      out.push_back(e.doc_);
      out.back().default_text = e.show_(defaults);
    }
    return out;
  }
  // One entry's value in `config` as YAML text (tests compare configs with it).
  std::string value_text(const std::string& key, const Config& config) const {
    Config copy = config;
    for (const Entry& e : entries_) {
      if (e.doc_.key == key) return e.show_(copy);
    }
    throw std::out_of_range("param table " + node_ + ": no key " + key);
  }

  // The section comments given to section(), in order.
  const std::vector<std::pair<std::string, std::string>>& sections() const { return sections_; }

  std::string yaml(std::string_view header_comment) const {
    return params_yaml(node_, header_comment, docs(), sections_);
  }
  std::string yaml() const { return yaml(header_); }
  std::string markdown() const { return params_markdown(docs()); }
  const std::string& node() const { return node_; }

 private:
  template <typename Field>
  using FieldType = std::remove_cvref_t<std::invoke_result_t<Field&, Config&>>;

  Entry& add_doc(std::string key, std::string unit, std::optional<Range> range, Choices choices,
                 std::string description) {
    for (const Entry& e : entries_) {
      if (e.doc_.key == key)
        throw std::logic_error("param table " + node_ + ": key " + key + " twice");
    }
    Entry& e = entries_.emplace_back();
    e.doc_ = ParamDoc{std::move(key),         std::move(unit), range, std::move(choices),
                      std::move(description), false,           {}};
    return e;
  }

  template <typename Field>
  Entry& add_field(std::string key, Field field, std::string unit, std::optional<Range> range,
                   Choices choices, std::string description) {
    Entry& e =
        add_doc(std::move(key), std::move(unit), range, std::move(choices), std::move(description));
    e.read_ = [field, range, choices = e.doc_.choices](ParamFile& f, Config& c,
                                                       const std::string& k) {
      auto& out = std::invoke(field, c);
      using T = std::remove_cvref_t<decltype(out)>;
      if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::vector<std::string>>) {
        return f.get(k, out);
      } else if constexpr (std::is_same_v<T, std::string>) {
        return f.get(k, out, choices);
      } else {
        return f.get(k, out, range);
      }
    };
    e.show_ = [field](Config& c) { return param_value_text(std::invoke(field, c)); };
    return e;
  }

  std::string node_;
  std::string header_;
  std::vector<Entry> entries_;
  std::vector<std::pair<std::string, std::string>> sections_;
};

}  // namespace evrace::core
