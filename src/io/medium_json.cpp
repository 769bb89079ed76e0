// SPDX-License-Identifier: Apache-2.0
// Medium ⇄ JSON with strict validation (schema in include/media/io/medium_json.h).
#include "media/io/medium_json.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <set>
#include <vector>

#include "atomic_write.h"
#include "media/presets.h"
#include "printable.h"

namespace media {
namespace {

using nlohmann::json;

std::string type_name(const json& j) { return j.type_name(); }

void only_keys(const json& obj, const std::string& path, const std::set<std::string>& allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!allowed.count(it.key())) {
      fail(path + "." + printable(it.key()), "present", "unknown key (schema version 1)");
    }
  }
}

const json& required(const json& obj, const std::string& path, const std::string& key) {
  auto it = obj.find(key);
  if (it == obj.end()) fail(path + "." + key, "missing", "required key");
  return *it;
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, type_name(j), "must be a number");
  const double v = j.get<double>();
  require_finite(path, v);
  return v;
}

Rgb rgb(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) {
    fail(path, j.is_array() ? std::to_string(j.size()) + " elements" : type_name(j),
         "must be an array of 3 numbers [r, g, b]");
  }
  return {number(j[0], path + "[0]"), number(j[1], path + "[1]"), number(j[2], path + "[2]")};
}

std::vector<double> numbers(const json& j, const std::string& path) {
  if (!j.is_array()) fail(path, type_name(j), "must be an array of numbers");
  std::vector<double> v;
  v.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) v.push_back(number(j[i], path + "[" + std::to_string(i) + "]"));
  return v;
}

json rgb_json(const Rgb& c) { return json::array({c.r, c.g, c.b}); }

PhaseTerm term_from_json(const json& t, const std::string& path) {
  if (!t.is_object()) fail(path, type_name(t), "must be an object");
  const json& type_j = required(t, path, "type");
  if (!type_j.is_string()) fail(path + ".type", type_name(type_j), "must be a string");
  const std::string type_s = type_j.get<std::string>();
  const auto type = phase_type_from_string(type_s);
  if (!type) fail(path + ".type", printable(type_s), "unknown phase type");
  PhaseTerm term;
  term.sigma_s = rgb(required(t, path, "sigma_s"), path + ".sigma_s");
  term.phase.type = *type;
  // The keys of this type's row: its scalar parameters, or the table's "mu" and "value".
  const PhaseTypeInfo& row = phase_type_info(*type);
  std::set<std::string> keys = {"type", "sigma_s"};
  for (const PhaseParam& q : row.params) keys.emplace(q.name);
  if (row.tabulated) keys.insert({"mu", "value"});
  only_keys(t, path, keys);
  for (const PhaseParam& q : row.params) {
    const std::string key(q.name);
    term.phase.*q.member = number(required(t, path, key), path + "." + key);
  }
  if (row.tabulated) {
    term.phase.table = std::make_shared<TabulatedPhase>(numbers(required(t, path, "mu"), path + ".mu"),
                                                        numbers(required(t, path, "value"), path + ".value"),
                                                        path);
  }
  return term;
}

}  // namespace

std::string to_json(const Medium& m) {
  json j;
  j["polyvol_medium"] = 1;
  if (!m.name().empty()) j["name"] = m.name();
  j["mode"] = std::string(to_string(m.mode()));
  j["absorption"] = rgb_json(m.absorption());
  json terms = json::array();
  for (const PhaseTerm& t : m.terms()) {
    json o;
    o["type"] = std::string(to_string(t.phase.type));
    o["sigma_s"] = rgb_json(t.sigma_s);
    const PhaseTypeInfo& row = phase_type_info(t.phase.type);
    for (const PhaseParam& q : row.params) o[std::string(q.name)] = t.phase.*q.member;
    if (row.tabulated) {
      o["mu"] = t.phase.table->mu();
      o["value"] = t.phase.table->raw_values();
    }
    terms.push_back(std::move(o));
  }
  j["terms"] = std::move(terms);
  // nlohmann writes doubles with the shortest round-trip representation.
  return j.dump(2) + "\n";
}

Medium medium_from_json(std::string_view text) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    fail("json", std::to_string(e.byte) + " (byte)", std::string("parse error: ") + e.what());
  } catch (const json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e400'": also a parse error for the caller
    // (a ValidationError, as documented; it used to escape load_medium's Result as json::exception).
    fail("json", "invalid", std::string("parse error: ") + e.what());
  }
  const std::string root = "medium";
  if (!j.is_object()) fail(root, type_name(j), "must be a JSON object");
  only_keys(j, root, {"polyvol_medium", "name", "mode", "absorption", "terms"});
  const json& ver = required(j, root, "polyvol_medium");
  if (!ver.is_number_integer() || ver.get<long long>() != 1) {
    // Quote scalars only: dump() of a deeply nested array recurses once per level (a 100 kB
    // "[[[[…" overflowed the stack here).
    fail(root + ".polyvol_medium", ver.is_primitive() ? ver.dump() : type_name(ver),
         "unsupported schema version (expected 1)");
  }
  std::string name;
  if (j.contains("name")) {
    if (!j["name"].is_string()) fail(root + ".name", type_name(j["name"]), "must be a string");
    name = j["name"].get<std::string>();
  }
  PhaseMode mode = PhaseMode::physical;
  if (j.contains("mode")) {
    if (!j["mode"].is_string()) fail(root + ".mode", type_name(j["mode"]), "must be a string");
    const auto m = phase_mode_from_string(j["mode"].get<std::string>());
    if (!m) fail(root + ".mode", printable(j["mode"].get<std::string>()), "must be \"physical\" or \"gameworks\"");
    mode = *m;
  }
  const Rgb absorption = rgb(required(j, root, "absorption"), root + ".absorption");
  const json& terms_j = required(j, root, "terms");
  if (!terms_j.is_array()) fail(root + ".terms", type_name(terms_j), "must be an array");
  std::vector<PhaseTerm> terms;
  for (std::size_t i = 0; i < terms_j.size(); ++i) {
    terms.push_back(term_from_json(terms_j[i], "terms[" + std::to_string(i) + "]"));
  }
  return Medium(std::move(terms), absorption, mode, std::move(name));
}

Result<Medium> load_medium(const std::string& path) {
  auto text = io::read_file(path, medium_file_max_bytes, "a medium file");
  if (!text) return text.error();
  try {
    return medium_from_json(text.value());
  } catch (const ValidationError& e) {
    return Error{ErrorCode::invalid_data, path + ": " + e.what()};
  }
}

Result<Medium> medium_by_name_or_file(const std::string& spec) {
  if (auto p = presets::by_name(spec)) return *p;
  auto m = load_medium(spec);
  if (m || m.error().code != ErrorCode::io_open) return m;
  const std::string names = presets::name_list();
  std::string q(1, '\'');  // appended, not literal + rvalue: GCC 12's false -Wrestrict (cli_parse.h quote)
  q += printable(spec);
  q += '\'';
  return Error{ErrorCode::io_open,
               "unknown medium " + q + ": not a preset (" + names + ") and " + m.error().message};
}

Result<void> save_medium(const Medium& m, const std::string& path) {
  return io::write_file_atomic(path, to_json(m));
}

}  // namespace media
