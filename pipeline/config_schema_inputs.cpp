// The config schema's input sections: inputs (roots, globs, formats, clip settings, file
// overrides) and normalise, as tables of {key, parser, emitter} (pipeline/config_reader.h).
#include <algorithm>
#include <span>
#include <utility>

#include "core/normalise.h"
#include "pipeline/config_reader.h"

namespace footfall::pipeline::config_detail {
namespace {

// ---------------------------------------------------------------------------------------
// Clip settings (inputs.clip, a root, a file override)

constexpr Field<ClipSettings> kClipFields[] = {
    {"units",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (r.is_auto(e.value)) s.unit_m.reset();
       else if (auto u = r.unit(e, p)) s.unit_m = *u;
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) { emit_opt(out, s.unit_m, "auto"); }},
    {"up_axis",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (r.is_auto(e.value)) s.up_axis.reset();
       else if (auto v = r.enumeration<core::UpAxis>(e.value, e.key_node, p, core::kUpAxisNames, "auto")) s.up_axis = *v;
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) {
       out << (s.up_axis ? std::string(core::enum_name<core::UpAxis>(core::kUpAxisNames, *s.up_axis)) : "auto");
     }},
    {"fps",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (r.is_auto(e.value)) s.fps.reset();
       else if (auto v = r.number_or_auto(e, p, 0.0, 10000.0)) s.fps = *v;
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) { emit_opt(out, s.fps, "auto"); }},
    {"joint_map",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (auto m = r.joint_map(e, p)) s.joint_map = std::move(*m);
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) { emit_joint_map(out, s.joint_map); },
     nullptr, list_roles},
    {"trim_converter_frames",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (r.is_auto(e.value)) {
         s.trim_converter_frames.reset();
       } else if (r.plain_scalar(e.value) && !Reader::is_integer_text(e.value.Scalar())) {
         r.error(p, e.value, "expected auto or a frame count, found " + Reader::kind_of(e.value), e.key_node);
       } else if (auto v = r.integer(e, p, 0, 100000)) {
         s.trim_converter_frames = static_cast<int>(*v);
       }
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) {
       out << (s.trim_converter_frames ? std::to_string(*s.trim_converter_frames) : std::string("auto"));
     }},
    {"translation",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (auto v = r.enumeration<core::TranslationConvention>(e.value, e.key_node, p, core::kTranslationConventionNames))
         s.translation = *v;
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) {
       out << std::string(core::enum_name<core::TranslationConvention>(core::kTranslationConventionNames, s.translation));
     }},
    {"asf_skeleton",
     [](Reader& r, const Entry& e, const std::string& p, ClipSettings& s) {
       if (r.is_auto(e.value)) {
         s.asf_skeleton.clear();
       } else if (auto path = r.string(e, p)) {
         if (!Reader::has_extension(*path, ".asf")) r.error(p, e.value, "must be auto or an .asf file, found '" + *path + "'", e.key_node);
         else s.asf_skeleton = r.resolve(*path);
       }
     },
     [](YAML::Emitter& out, const ClipSettings& s, const EmitOptions&) {
       if (s.asf_skeleton.empty()) out << "auto";
       else emit_str(out, s.asf_skeleton);
     }},
};
static_assert(complete(kClipFields));

void list_clip_keys(const std::string& path, std::vector<std::string>& out) {
  list_fields<ClipSettings>(kClipFields, path, out);
}

// A list of mappings that each hold `lead` (required) and clip settings: inputs.roots
// entries (a bare string is a root path too) and inputs.files entries.
template <typename T>
void read_settings_list(Reader& r, const Entry& e, const std::string& path, std::string_view lead,
                        const std::string& missing, std::vector<T>& out,
                        bool (*set_lead)(Reader&, const Entry&, const std::string&, T&)) {
  if (!e.value.IsSequence()) {
    r.error(path, e.value, "expected a list, found " + Reader::kind_of(e.value), e.key_node);
    return;
  }
  out.clear();
  const std::vector<std::string_view> names = names_of<ClipSettings>(kClipFields, {lead});
  for (std::size_t i = 0; i < e.value.size(); ++i) {
    const std::string ip = path + "[" + std::to_string(i) + "]";
    const YAML::Node item = e.value[i];
    r.remember(ip, item, e.value);
    T value;
    if (item.IsScalar() && lead == "path") {
      if (!set_lead(r, {"", e.value, item}, ip, value)) continue;
    } else if (item.IsMap()) {
      auto entries = r.mapping(item, ip, names);
      if (!entries) continue;
      bool ok = true;
      for (const Entry& c : *entries) {
        const std::string cp = Reader::join_path(ip, c.key);
        if (c.key == lead) ok = set_lead(r, c, cp, value) && ok;
        else parse_entry<ClipSettings>(r, c, cp, kClipFields, value.settings);
      }
      if (!has(*entries, lead)) {
        r.error(Reader::join_path(ip, lead), item, missing);
        continue;
      }
      if (!ok) continue;
    } else {
      r.error(ip, item, "expected a mapping with '" + std::string(lead) + "', found " + Reader::kind_of(item), e.value);
      continue;
    }
    out.push_back(std::move(value));
  }
}

bool pattern_ok(Reader& r, const std::string& s, const std::string& path, const YAML::Node& at) {
  if (s.front() == '/') {
    r.error(path, at, "patterns match paths relative to an input root; drop the leading '/' in '" + s + "'");
    return false;
  }
  if (s.find('\\') != std::string::npos) {
    r.error(path, at, "patterns use '/' between folders, found '\\' in '" + s + "'");
    return false;
  }
  return true;
}

void parse_roots(Reader& r, const Entry& e, const std::string& path, InputsConfig& in) {
  read_settings_list<InputRoot>(
      r, e, path, "path", "missing required key 'path' (the folder to scan)", in.roots,
      [](Reader& rd, const Entry& c, const std::string& p, InputRoot& root) {
        auto s = rd.string(c, p);
        if (s) root.path = rd.resolve(*s);
        return s.has_value();
      });
  // The same folder twice would read its clips twice.
  for (std::size_t i = 1; i < in.roots.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (in.roots[i].path != in.roots[j].path) continue;
      const std::string ip = path + "[" + std::to_string(i) + "]";
      r.error(ip, e.value[i], "folder '" + in.roots[i].path + "' is listed twice in inputs.roots; its clips would be read twice", e.value);
      in.roots.erase(in.roots.begin() + static_cast<std::ptrdiff_t>(i--));
      break;
    }
  }
}

void emit_roots(YAML::Emitter& out, const InputsConfig& in, const EmitOptions& o) {
  out << YAML::BeginSeq;
  for (const InputRoot& root : in.roots) {
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value;
    emit_str(out, o.with_paths ? root.path : std::string("."));
    emit_entries<ClipSettings>(out, kClipFields, root.settings, o);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void parse_files(Reader& r, const Entry& e, const std::string& path, InputsConfig& in) {
  read_settings_list<FileOverride>(
      r, e, path, "match", "missing required key 'match' (a glob such as \"75_*.bvh\")", in.files,
      [](Reader& rd, const Entry& c, const std::string& p, FileOverride& f) {
        auto s = rd.string(c, p);
        if (!s || !pattern_ok(rd, *s, p, c.value)) return false;
        f.match = *s;
        return true;
      });
}

void emit_files(YAML::Emitter& out, const InputsConfig& in, const EmitOptions& o) {
  out << YAML::BeginSeq;
  for (const FileOverride& f : in.files) {
    out << YAML::BeginMap << YAML::Key << "match" << YAML::Value;
    emit_str(out, f.match);
    emit_entries<ClipSettings>(out, kClipFields, f.settings, o);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void parse_globs(Reader& r, const Entry& e, const std::string& path, InputsConfig& in) {
  if (!e.value.IsSequence() || e.value.size() == 0) {
    r.error(path, e.value, "expected a list of globs, e.g. [\"**/*.bvh\"], found " + Reader::kind_of(e.value), e.key_node);
    return;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < e.value.size(); ++i) {
    const std::string ip = path + "[" + std::to_string(i) + "]";
    auto s = r.string({"", e.value, e.value[i]}, ip);
    if (!s || !pattern_ok(r, *s, ip, e.value[i])) return;
    out.push_back(*s);
  }
  in.globs = std::move(out);
}

constexpr Field<InputsConfig> kInputsFields[] = {
    {"roots", parse_roots, emit_roots, nullptr,
     [](const std::string& p, std::vector<std::string>& out) {
       out.push_back(p + "[].path");
       list_clip_keys(p + "[]", out);
     }},
    {"globs", parse_globs,
     [](YAML::Emitter& out, const InputsConfig& in, const EmitOptions&) {
       out << YAML::Flow << YAML::BeginSeq;
       for (const std::string& g : in.globs) emit_str(out, g);
       out << YAML::EndSeq;
     }},
    {"formats",
     [](Reader& r, const Entry& e, const std::string& p, InputsConfig& in) {
       if (auto f = r.enum_list<core::SourceFormat>(e, p, core::kSourceFormatNames)) in.formats = std::move(*f);
     },
     [](YAML::Emitter& out, const InputsConfig& in, const EmitOptions&) {
       emit_enum_list<core::SourceFormat>(out, core::kSourceFormatNames, in.formats);
     }},
    {"clip",
     [](Reader& r, const Entry& e, const std::string& p, InputsConfig& in) {
       read_fields<ClipSettings>(r, e.value, p, kClipFields, in.clip, e.key_node);
     },
     [](YAML::Emitter& out, const InputsConfig& in, const EmitOptions& o) {
       emit_fields<ClipSettings>(out, kClipFields, in.clip, o);
     },
     nullptr, list_clip_keys},
    {"files", parse_files, emit_files, nullptr,
     [](const std::string& p, std::vector<std::string>& out) {
       out.push_back(p + "[].match");
       list_clip_keys(p + "[]", out);
     }},
};
static_assert(complete(kInputsFields));

constexpr Field<NormaliseConfig> kNormaliseFields[] = {
    {"resample_fps",
     [](Reader& r, const Entry& e, const std::string& p, NormaliseConfig& n) {
       if (r.plain_scalar(e.value) && e.value.Scalar() == "none") {
         n.resample_fps.reset();
       } else if (r.plain_scalar(e.value) && !Reader::parse_double(e.value.Scalar())) {
         r.error(p, e.value, "expected none or a frame rate, found " + Reader::kind_of(e.value), e.key_node);
       } else if (auto v = r.number(e, p, 0.0, 1000.0, true)) {
         n.resample_fps = *v;
       }
     },
     [](YAML::Emitter& out, const NormaliseConfig& n, const EmitOptions&) { emit_opt(out, n.resample_fps, "none"); }},
};
static_assert(complete(kNormaliseFields));

}  // namespace

std::span<const Field<InputsConfig>> inputs_fields() { return kInputsFields; }
std::span<const Field<NormaliseConfig>> normalise_fields() { return kNormaliseFields; }

}  // namespace footfall::pipeline::config_detail
