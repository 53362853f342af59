#include "io/report/stats_json.h"

#include <algorithm>

#include "io/report/report_json.h"

namespace footfall::io {

namespace report_json {

core::Error parse_error(const std::string& path, std::string_view text, const json::parse_error& e) {
  // e.byte is 1-based and points just past the offending character.
  const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  // nlohmann's message starts "[json.exception.parse_error.101] parse error at line L, column C: ".
  std::string message = e.what();
  const std::size_t colon = message.find(": ");
  if (colon != std::string::npos) message = message.substr(colon + 2);
  return core::make_error(core::ErrorCode::Syntax, path, line, column, "not JSON: " + message);
}

core::Error schema_error(const std::string& path, const std::string& what, const SchemaError& e) {
  return core::make_error(core::ErrorCode::Syntax, path, 0, 0,
                          what + ": " + (e.key.empty() ? std::string("the document") : "'" + e.key + "'") + ": " +
                              e.message);
}

void write_schema_version(Writer& w) { w.field("schema_version", kSchemaVersion); }

void read_schema_version(Reader& r) {
  int version = 0;
  r.field("schema_version", version);
  if (version != kSchemaVersion) {
    throw SchemaError{"schema_version", "version " + std::to_string(version) + ", this footfall reads version " +
                                            std::to_string(kSchemaVersion)};
  }
}

}  // namespace report_json

namespace rj = report_json;

std::string format_stats_json(const core::RetargetStats& stats) {
  return rj::format_document([&](rj::Writer& w) { rj::visit_stats(w, stats); });
}

core::Result<core::RetargetStats> parse_stats_json(std::string_view text, const std::string& path) {
  return rj::parse_document<core::RetargetStats>(text, path, "stats record",
                                                 [](rj::Reader& r, core::RetargetStats& s) { rj::visit_stats(r, s); });
}

std::string format_stats_records_json(const std::vector<core::RetargetStats>& records) {
  return rj::format_document(
      [&](rj::Writer& w) { w.array("records", records, [](rj::Writer& r, const auto& s) { rj::visit_stats(r, s); }); });
}

core::Result<std::vector<core::RetargetStats>> parse_stats_records_json(std::string_view text, const std::string& path) {
  return rj::parse_document<std::vector<core::RetargetStats>>(
      text, path, "stats records", [](rj::Reader& r, std::vector<core::RetargetStats>& out) {
        r.array("records", out, [](rj::Reader& x, auto& s) { rj::visit_stats(x, s); });
      });
}

std::string format_metrics_report_json(const MetricsReport& report) {
  return rj::format_document([&](rj::Writer& w) {
    w.field("file", report.file);
    if (report.reference.empty()) {
      w.field("floor_height_m", report.floor_height_m);
      w.object("source", [&](rj::Writer& m) { rj::visit_metrics(m, report.metrics); });
    } else {
      w.field("reference", report.reference);
      w.field("ground_height_m", report.ground_height_m);
      w.object("retarget", [&](rj::Writer& m) { rj::visit_metrics(m, report.metrics); });
    }
  });
}

}  // namespace footfall::io
