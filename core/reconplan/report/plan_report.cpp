#include "reconplan/report/plan_report.h"

#include <fstream>
#include <string_view>

#include <spdlog/spdlog.h>

#include "reconplan/report/base64.h"
#include "reconplan/report/embedded_assets.h"
#include "reconplan/report/report_payload.h"
#include "reconplan/util/error.h"

namespace reconplan::report {
namespace {

/// JSON inside <script>: "</" would end the element early ("<\/" means the same to JSON).
std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += "<\\";
    else out += text[i];
  }
  return out;
}

std::string_view script_asset(Asset asset) {
  const std::string_view text = embedded_asset(asset);
  // Compiled-in files are fixed, but a future three.js could carry the sequence in a string.
  if (text.find("</script") != std::string_view::npos) {
    throw Error("report: an embedded script contains '</script' and cannot be inlined (rebuild against another libjs-three)");
  }
  return text;
}

void write_data(std::ostream& out, const ReportPayload& payload) {
  out << "<script type=\"application/json\" id=\"report-meta\">" << script_safe_json(payload.meta) << "</script>\n";
  for (const TypedBuffer& b : payload.buffers) {
    out << "<script type=\"application/octet-stream\" data-buffer=\"" << b.name << "\" data-type=\"" << b.type << "\">"
        << base64_encode(b.bytes) << "</script>\n";
  }
}

}  // namespace

std::filesystem::path write_plan_report(const std::filesystem::path& output_dir, const ReportOptions& options) {
  const PlanOutputs outputs = read_plan_outputs(output_dir);
  const ReportPayload payload = build_report_payload(outputs, options);

  const std::filesystem::path path = output_dir / "report.html";
  const std::filesystem::path partial = output_dir / "report.html.partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write '" + partial.string() + "' (is the output directory writable?)");
    // The template's {{NAME}} markers are replaced in one pass, in order; the inlined files are
    // written as they are (they are never searched for markers).
    const std::string_view page = embedded_asset(Asset::ReportHtml);
    std::size_t at = 0;
    while (true) {
      const std::size_t open = page.find("{{", at);
      if (open == std::string_view::npos) break;
      const std::size_t close = page.find("}}", open);
      if (close == std::string_view::npos) break;
      out << page.substr(at, open - at);
      const std::string_view name = page.substr(open + 2, close - open - 2);
      if (name == "CSS") out << embedded_asset(Asset::ReportCss);
      else if (name == "THREE_JS") out << script_asset(Asset::ThreeJs);
      else if (name == "ORBIT_CONTROLS_JS") out << script_asset(Asset::OrbitControlsJs);
      else if (name == "REPORT_JS") out << script_asset(Asset::ReportJs);
      else if (name == "DATA") write_data(out, payload);
      else throw Error("report template: unknown marker {{" + std::string(name) + "}}");
      at = close + 2;
    }
    out << page.substr(at);
    out.close();
    if (!out) throw InputError("cannot write '" + partial.string() + "' (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw InputError("cannot move '" + partial.string() + "' to '" + path.string() + "': " + ec.message());
  spdlog::info("report: {} ({:.1f} MB; {} of {} samples, {} of {} triangles shown)", path.string(),
               static_cast<double>(std::filesystem::file_size(path)) / 1e6,
               payload.meta["samples"]["display_count"].get<std::size_t>(), payload.meta["samples"]["count"].get<std::size_t>(),
               payload.meta["mesh"]["display_triangles"].get<std::size_t>(), payload.meta["mesh"]["triangles"].get<std::size_t>());
  return path;
}

}  // namespace reconplan::report
