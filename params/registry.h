#pragma once
// The one registry from a key's prefix to the table that declares it. A room that gathers several
// configurations into one struct (the evaluation's Scenario: camera, tracker, stereo, ...) lists
// each table once, with its prefix and the member it fills; setting a key, checking every config,
// listing the current values and describing every key then go through that one list, so no caller
// writes the tables out by hand. Standard C++ alone, like parameter_table.h.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "params/parameter_table.h"

namespace pgt::params {

template <class Bundle>
class Registry {
 public:
  // One table (or a set of keys with code of its own, such as the scenario families' param.*)
  // as the registry sees it.
  struct Entry {
    std::string prefix;  // "tracker.", "camera.", or "" for the bare keys (frames, dt, ...)
    bool listed = true;  // its keys go into values() (a run's settings list)
    std::function<bool(std::string_view key)> declares;
    // Parses the value into the bundle: nullopt, or why not (the bundle is unchanged then).
    std::function<std::optional<std::string>(Bundle&, std::string_view key, std::string_view value)> set;
    // The first rule the bundle's config breaks (ranges and the rules between fields).
    std::function<std::optional<ParameterError>(const Bundle&)> check;
    std::function<std::vector<std::pair<std::string, std::string>>(const Bundle&)> values;
    std::function<std::vector<ParameterInfo>()> describe;
    // A rule's prefixes: checked when one of their keys is set, not by check() (rule()).
    std::vector<std::string> watches;
  };

  // A configuration's table and the member of the bundle it fills. `validate` adds the rules
  // between fields (the config's own validate()); without it the table's range check is used.
  template <class Config>
  static Entry table(std::string prefix, const ParameterTable<Config>& table, Config Bundle::*member, bool listed = true,
                     std::optional<ParameterError> (*validate)(const Config&) = nullptr) {
    Entry e;
    e.prefix = std::move(prefix);
    e.listed = listed;
    e.declares = [&table](std::string_view key) { return table.find(key) != nullptr; };
    e.set = [&table, member](Bundle& b, std::string_view key, std::string_view value) -> std::optional<std::string> {
      if (auto error = table.set(b.*member, key, value)) return error->message;
      return std::nullopt;
    };
    e.check = [&table, member, validate](const Bundle& b) { return validate ? validate(b.*member) : table.check(b.*member); };
    e.values = [&table, member](const Bundle& b) { return table.values(b.*member); };
    e.describe = [&table] { return table.describe(); };
    return e;
  }

  // The bundle's own table (keys of the bundle struct itself), checked like any other (a value
  // the bundle was given without a setting, such as a count derived from another file).
  static Entry own(std::string prefix, const ParameterTable<Bundle>& table, bool listed = false) {
    Entry e;
    e.prefix = std::move(prefix);
    e.listed = listed;
    e.declares = [&table](std::string_view key) { return table.find(key) != nullptr; };
    e.set = [&table](Bundle& b, std::string_view key, std::string_view value) -> std::optional<std::string> {
      if (auto error = table.set(b, key, value)) return error->message;
      return std::nullopt;
    };
    e.check = [&table](const Bundle& b) { return table.check(b); };
    e.values = [&table](const Bundle& b) { return table.values(b); };
    e.describe = [&table] { return table.describe(); };
    return e;
  }

  // A rule between keys of several tables (a limit on their product, one config's field against
  // another's): no keys of its own. `watches` empty: checked with the rest by check(), once every
  // setting is in; else checked by set() right after a key under one of those prefixes is set, on
  // the bundle as it is then (so the setting that crosses the rule is the one named), and not
  // again by check(). Its error names the key it is about.
  static Entry rule(std::function<std::optional<ParameterError>(const Bundle&)> check,
                    std::vector<std::string> watches = {}) {
    Entry e;
    e.listed = false;
    e.declares = [](std::string_view) { return false; };
    e.values = [](const Bundle&) { return std::vector<std::pair<std::string, std::string>>(); };
    e.describe = [] { return std::vector<ParameterInfo>(); };
    e.check = std::move(check);
    e.watches = std::move(watches);
    return e;
  }

  explicit Registry(std::vector<Entry> entries) : entries_(std::move(entries)) {
    // A key is declared by one table only (within one, ParameterTable refuses it twice; the
    // scenario families list a key once per family that has it).
    std::vector<std::string> earlier;
    for (const auto& e : entries_) {
      std::vector<std::string> mine;
      for (const auto& info : e.describe()) {
        if (info.key.compare(0, e.prefix.size(), e.prefix) != 0)
          throw std::logic_error("parameter '" + info.key + "' outside its table's prefix '" + e.prefix + "'");
        for (const auto& k : earlier)
          if (k == info.key) throw std::logic_error("parameter '" + info.key + "' declared in two tables");
        mine.push_back(info.key);
      }
      earlier.insert(earlier.end(), mine.begin(), mine.end());
    }
  }

  // The entry that declares `key`: the first whose prefix it starts with and that declares it.
  const Entry* find(std::string_view key) const {
    for (const auto& e : entries_)
      if (key.substr(0, e.prefix.size()) == e.prefix && e.declares(key)) return &e;
    return nullptr;
  }

  // Parses one value straight into its config: nullopt, or the error (unknown key, unreadable
  // value, out of range); the bundle is unchanged then.
  // A rule watching the key (rule()) is checked on the result, its message under `key`.
  std::optional<ParameterError> set(Bundle& bundle, std::string_view key, std::string_view value) const {
    const Entry* e = find(key);
    if (!e) return ParameterError{std::string(key), "unknown key"};
    std::vector<const Entry*> rules;
    for (const auto& r : entries_)
      for (const auto& prefix : r.watches)
        if (key.substr(0, prefix.size()) == prefix) {
          rules.push_back(&r);
          break;
        }
    if (rules.empty()) {
      if (auto why = e->set(bundle, key, value)) return ParameterError{std::string(key), *why};
      return std::nullopt;
    }
    Bundle trial = bundle;
    if (auto why = e->set(trial, key, value)) return ParameterError{std::string(key), *why};
    for (const Entry* r : rules)
      if (auto error = r->check(trial)) return ParameterError{std::string(key), error->message};
    bundle = std::move(trial);
    return std::nullopt;
  }

  // The first rule any config breaks, in registration order (the rules set() checks aside).
  std::optional<ParameterError> check(const Bundle& bundle) const {
    for (const auto& e : entries_)
      if (e.check && e.watches.empty())
        if (auto error = e.check(bundle)) return error;
    return std::nullopt;
  }

  // Every listed key with its current value, table by table in registration order.
  std::vector<std::pair<std::string, std::string>> values(const Bundle& bundle) const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : entries_)
      if (e.listed)
        for (auto& entry : e.values(bundle)) out.push_back(std::move(entry));
    return out;
  }

  // Every key's declaration, table by table in registration order.
  std::vector<ParameterInfo> describe() const {
    std::vector<ParameterInfo> out;
    for (const auto& e : entries_)
      for (auto& info : e.describe()) out.push_back(std::move(info));
    return out;
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace pgt::params
