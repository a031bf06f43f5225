#include "evaluation/report/metrics_json.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include "evaluation/report/report.h"

namespace pgt::eval {
namespace {

// One level of the nested metrics: a leaf holds a value, an inner node its children.
struct Node {
  std::optional<double> value;
  std::map<std::string, Node> children;  // sorted: stable key order
};

// "objects.<id>.<metric>" -> {objects, id, metric} (the id may contain dots); any other key
// splits at every dot.
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  const std::string objects = "objects.";
  if (key.compare(0, objects.size(), objects) == 0) {
    const auto last = key.rfind('.');
    if (last > objects.size()) {
      parts = {"objects", key.substr(objects.size(), last - objects.size()), key.substr(last + 1)};
    } else {
      parts = {"objects", key.substr(objects.size())};
    }
  } else {
    std::size_t start = 0;
    while (true) {
      const auto dot = key.find('.', start);
      parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }
  for (const auto& p : parts) {
    if (p.empty()) throw std::runtime_error("metrics.json: metric key '" + key + "' has an empty segment");
  }
  return parts;
}

void insert(Node& root, const std::string& key, double value) {
  Node* node = &root;
  const auto parts = split_key(key);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (node->value) throw std::runtime_error("metrics.json: metric key '" + key + "' extends a key that has a value");
    node = &node->children[parts[i]];
  }
  if (!node->children.empty()) throw std::runtime_error("metrics.json: metric key '" + key + "' is also a prefix of other keys");
  node->value = value;
}

void write_node(std::string& out, const Node& node, int depth) {
  if (node.value) {
    out += json_number(*node.value);
    return;
  }
  const std::string indent(static_cast<std::size_t>(2 * (depth + 1)), ' ');
  out += "{";
  bool first = true;
  for (const auto& [name, child] : node.children) {
    out += first ? "\n" : ",\n";
    first = false;
    out += indent + json_quote(name) + ": ";
    write_node(out, child, depth + 1);
  }
  out += "\n" + std::string(static_cast<std::size_t>(2 * depth), ' ') + "}";
}

}  // namespace

std::string json_quote(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;  // UTF-8 passes through unchanged
        }
    }
  }
  return out + "\"";
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[32];
  if (std::abs(value) < 1e15 && value == std::floor(value)) {
    std::snprintf(buf, sizeof buf, "%.0f", value);
    // -0 prints as "-0": keep it plain.
    if (std::string(buf) == "-0") return "0";
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", value);
  }
  return buf;
}

std::string metrics_json_text(const RunRecord& record) {
  Node metrics;
  for (const auto& [key, value] : record.metrics) {
    if (key == "scenario" || key == "frames" || key == "seed" || key == "checks" || key.rfind("checks.", 0) == 0)
      throw std::runtime_error("metrics.json: metric key '" + key + "' clashes with a reserved top-level key");
    insert(metrics, key, value);
  }

  std::string out = "{\n";
  out += "  \"scenario\": " + json_quote(record.scenario) + ",\n";
  out += "  \"frames\": " + std::to_string(record.frames) + ",\n";
  out += "  \"seed\": " + std::to_string(record.seed) + ",\n";
  for (const auto& [name, child] : metrics.children) {
    out += "  " + json_quote(name) + ": ";
    write_node(out, child, 1);
    out += ",\n";
  }
  out += "  \"checks\": [";
  for (std::size_t i = 0; i < record.checks.size(); ++i) {
    const CheckResult& c = record.checks[i];
    out += i == 0 ? "\n" : ",\n";
    out += "    {\"metric\": " + json_quote(c.metric);
    out += ", \"value\": " + (c.value ? json_number(*c.value) : std::string("null"));
    if (c.min) out += ", \"min\": " + json_number(*c.min);
    if (c.max) out += ", \"max\": " + json_number(*c.max);
    out += std::string(", \"pass\": ") + (c.pass ? "true" : "false");
    if (c.expect_fail) out += ", \"expect_fail\": " + json_quote(*c.expect_fail);
    out += ", \"status\": " + json_quote(c.status()) + "}";
  }
  out += record.checks.empty() ? "]\n" : "\n  ]\n";
  out += "}\n";
  return out;
}

void write_metrics_json(const RunRecord& record, const std::filesystem::path& file) {
  write_text_file(file, metrics_json_text(record));
}

}  // namespace pgt::eval
