# Generates a C++ source holding every scenarios/presets/<kind>/<name>.yaml as a string, so the
# binary carries its presets. Run as: cmake -DPRESET_DIR=… -DOUT=… -P EmbedPresets.cmake
file(GLOB_RECURSE files RELATIVE ${PRESET_DIR} ${PRESET_DIR}/*.yaml)
list(SORT files)
set(body "// Generated from scenarios/presets by cmake/EmbedPresets.cmake. Do not edit.\n#include \"sim/config.hpp\"\n#include <array>\nnamespace raydar {\nnamespace {\nstruct PresetEntry { std::string_view kind, name, text; };\n")
set(entries "")
set(i 0)
foreach(f ${files})
  file(READ ${PRESET_DIR}/${f} text)
  get_filename_component(kind ${f} DIRECTORY)
  get_filename_component(name ${f} NAME_WE)
  string(APPEND body "const char kPreset${i}[] = R\"raydar_preset(${text})raydar_preset\";\n")
  string(APPEND entries "  PresetEntry{\"${kind}\", \"${name}\", std::string_view(kPreset${i}, sizeof(kPreset${i}) - 1)},\n")
  math(EXPR i "${i} + 1")
endforeach()
list(LENGTH files n)
if(n EQUAL 0)
  string(APPEND body "const std::array<PresetEntry, 0> kPresets{};\n")
else()
  string(APPEND body "const std::array<PresetEntry, ${n}> kPresets{{\n${entries}}};\n")
endif()
string(APPEND body "}  // namespace\n
std::optional<std::string_view> preset_text(std::string_view kind, std::string_view name) {
  for (const auto& p : kPresets)
    if (p.kind == kind && p.name == name) return p.text;
  return std::nullopt;
}
std::vector<std::string> preset_names(std::string_view kind) {
  std::vector<std::string> out;
  for (const auto& p : kPresets)
    if (p.kind == kind) out.emplace_back(p.name);
  return out;
}
}  // namespace raydar\n")
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
