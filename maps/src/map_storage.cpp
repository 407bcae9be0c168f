#include "exabot/maps/map_storage.hpp"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <span>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "exabot/maps/landmark_file.hpp"
#include "exabot/executor/atomic_file.hpp"

namespace exabot::maps {
namespace fs = std::filesystem;

MapStorageError::MapStorageError(fs::path file, long record, const std::string& reason)
    : std::runtime_error(file.string() + (record >= 0 ? ", record " + std::to_string(record) : std::string()) +
                         ": " + reason),
      file_(std::move(file)),
      record_(record),
      reason_(reason) {}

namespace {

constexpr const char* kChecksumPrefix = "# crc32: ";
constexpr const char* kKindSegment = "landmark_segment";
constexpr const char* kKindPath = "path_following";


// The shared crash-safe writer (exabot/executor/atomic_file.hpp), its error as a MapIoError.
void write_map_file(const fs::path& path, std::span<const std::uint8_t> bytes) {
  try {
    exabot::write_file_atomically(path, bytes);
  } catch (const FileWriteError& e) {
    throw MapIoError(e.path(), -1, e.reason());
  }
}

std::vector<std::uint8_t> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapIoError(path, -1, "cannot open for reading");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MapIoError(path, -1, "read failed");
  return bytes;
}

const std::regex& landmark_file_pattern() {
  static const std::regex pattern(R"(edge_(\d+)(?:_c(\d+))?\.g(\d+)\.lmk)");
  return pattern;
}

// Highest generation among the landmark files present (0 when none): the next save uses a
// higher one, so it never overwrites a file the current index refers to.
std::uint64_t highest_generation(const fs::path& dir) {
  std::uint64_t highest = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, landmark_file_pattern())) {
      highest = std::max<std::uint64_t>(highest, std::stoull(m[3].str()));
    }
  }
  return highest;
}

std::string hex32(std::uint32_t v) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

// Parses a YAML scalar as T or throws a MapFormatError naming the field.
template <typename T>
T field(const YAML::Node& parent, const std::string& key, const std::string& where, const fs::path& file) {
  const YAML::Node node = parent[key];
  if (!node) throw MapFormatError(file, -1, where + ": missing field '" + key + "'");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw MapFormatError(file, -1, where + ": field '" + key + "' has a bad value");
  }
}

// One landmark file named by `entry` (landmark_count, file, file_bytes, file_crc32), checked
// against the index and the segment length.
std::vector<Landmark> load_landmarks(const fs::path& dir, const YAML::Node& entry, const std::string& where,
                                     const fs::path& index_path, double length_m) {
  const auto count = field<std::size_t>(entry, "landmark_count", where, index_path);
  const auto name = field<std::string>(entry, "file", where, index_path);
  const auto file_bytes = field<std::size_t>(entry, "file_bytes", where, index_path);
  const auto file_crc = field<std::string>(entry, "file_crc32", where, index_path);
  if (!std::regex_match(name, landmark_file_pattern())) {
    throw MapFormatError(index_path, -1, where + ": file name '" + name + "' is not edge_<id>[_c<k>].g<gen>.lmk");
  }
  const fs::path file = dir / name;
  const std::vector<std::uint8_t> bytes = read_file(file);
  if (bytes.size() != file_bytes) {
    throw MapFormatError(file, -1, "size " + std::to_string(bytes.size()) + " bytes, index says " +
                                       std::to_string(file_bytes));
  }
  std::vector<Landmark> landmarks = decode_landmarks(bytes, file);  // header, size, record and file CRCs
  // file_crc32 = the payload CRC (issue 15). An index written before holds the residue 2144df1c
  // (the CRC of the whole file, the same for every intact file: decode_landmarks checked it),
  // accepted with that old meaning.
  const std::string payload_crc = hex32(landmark_payload_crc32(bytes));
  if (payload_crc != file_crc && file_crc != hex32(kCrc32Residue)) {
    throw MapFormatError(file, -1, "payload checksum " + payload_crc + ", index says " + file_crc);
  }
  if (landmarks.size() != count) {
    throw MapFormatError(file, -1, std::to_string(landmarks.size()) + " records, index says " +
                                       std::to_string(count));
  }
  for (std::size_t r = 0; r < landmarks.size(); ++r) {
    const Landmark& l = landmarks[r];
    if (l.count < 1) throw MapFormatError(file, static_cast<long>(r), "count k is 0 (must be >= 1)");
    if (!(l.first_distance_m >= 0.0 && l.first_distance_m <= l.last_distance_m &&
          l.last_distance_m <= length_m * (1.0 + 1e-9) + 1e-9)) {
      throw MapFormatError(file, static_cast<long>(r), "distances break 0 <= f <= g <= s");
    }
  }
  return landmarks;
}

// The index's file_crc32 of a landmark file (issue 15).
std::string index_crc32(const std::vector<std::uint8_t>& bytes) { return hex32(landmark_payload_crc32(bytes)); }

bool has_hybrid_fields(const PathFollowingEdge& path) {
  return !path.appearance.empty() || path.end_azimuth_rad.has_value();
}

std::uint32_t index_version_for(const TopologicalMap& map) {
  for (const Edge& e : map.edges()) {
    const auto* path = std::get_if<PathFollowingEdge>(&e.kind);
    if (path != nullptr && has_hybrid_fields(*path)) return kIndexFormatVersionHybrid;
  }
  return map.descriptor_types().size() > 1 ? kIndexFormatVersionChannels : kIndexFormatVersionOneChannel;
}

template <std::size_t N>
void emit_numbers(YAML::Emitter& out, const std::array<double, N>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << v;
  out << YAML::EndSeq;
}

template <std::size_t N>
std::array<double, N> numbers(const YAML::Node& parent, const std::string& key, const std::string& where,
                              const fs::path& file) {
  const YAML::Node node = parent[key];
  if (!node) throw MapFormatError(file, -1, where + ": missing field '" + key + "'");
  if (!node.IsSequence() || node.size() != N) {
    throw MapFormatError(file, -1, where + ": field '" + key + "' must list " + std::to_string(N) + " numbers");
  }
  std::array<double, N> values{};
  for (std::size_t i = 0; i < N; ++i) {
    try {
      values[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      throw MapFormatError(file, -1, where + ": field '" + key + "' has a bad value");
    }
  }
  return values;
}

// A path edge's issue-13 fields (format version 3); their keys in an older version are refused.
void load_path_hybrid_fields(const YAML::Node& y, std::uint32_t version, const std::string& where,
                             const fs::path& index_path, PathFollowingEdge& path) {
  for (const char* key : {"appearance", "end_azimuth_rad"}) {
    if (y[key] && version < kIndexFormatVersionHybrid) {
      throw MapFormatError(index_path, -1, where + ": '" + key + "' needs format_version " +
                                               std::to_string(kIndexFormatVersionHybrid) + ", the index says " +
                                               std::to_string(version));
    }
  }
  if (const YAML::Node list = y["appearance"]) {
    if (!list.IsSequence()) throw MapFormatError(index_path, -1, where + ": 'appearance' must be a sequence");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string gwhere = where + ".appearance[" + std::to_string(i) + "]";
      if (!list[i].IsMap()) throw MapFormatError(index_path, -1, gwhere + ": must be a mapping");
      PathGaussian g;
      g.weight = field<double>(list[i], "weight", gwhere, index_path);
      g.mean_hsv = numbers<3>(list[i], "mean_hsv", gwhere, index_path);
      g.cov_hsv = numbers<9>(list[i], "cov_hsv", gwhere, index_path);
      path.appearance.push_back(g);
    }
  }
  if (y["end_azimuth_rad"]) path.end_azimuth_rad = field<double>(y, "end_azimuth_rad", where, index_path);
}

}  // namespace

void save_map(const TopologicalMap& map, const fs::path& dir) {
  map.validate();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw MapIoError(dir, -1, "cannot create directory: " + ec.message());

  const std::uint64_t generation = highest_generation(dir) + 1;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  const bool channels = map.descriptor_types().size() > 1;
  const std::uint32_t version = index_version_for(map);
  out << YAML::Key << "format_version" << YAML::Value << version;
  out << YAML::Key << "descriptor_type" << YAML::Value << map.descriptor_type();
  if (version >= kIndexFormatVersionChannels) {
    out << YAML::Key << "descriptor_types" << YAML::Value << YAML::Flow << map.descriptor_types();
  }
  out << YAML::Key << "descriptor_bytes" << YAML::Value << kDescriptorBytes;
  out << YAML::Key << "generation" << YAML::Value << generation;
  out << YAML::Key << "nodes" << YAML::Value << YAML::BeginSeq;
  for (const Node& n : map.nodes()) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << n.id << YAML::Key << "name"
        << YAML::Value << YAML::DoubleQuoted << n.name << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "edges" << YAML::Value << YAML::BeginSeq;
  std::set<std::string> written;
  for (const Edge& e : map.edges()) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << e.id;
    out << YAML::Key << "from" << YAML::Value << e.from;
    out << YAML::Key << "to" << YAML::Value << e.to;
    if (const auto* segment = std::get_if<LandmarkSegment>(&e.kind)) {
      const std::string name = "edge_" + std::to_string(e.id) + ".g" + std::to_string(generation) + ".lmk";
      const std::vector<std::uint8_t> bytes = encode_landmarks(segment->landmarks);
      write_map_file(dir / name, bytes);
      written.insert(name);
      out << YAML::Key << "kind" << YAML::Value << kKindSegment;
      out << YAML::Key << "azimuth_rad" << YAML::Value << segment->azimuth_rad;
      out << YAML::Key << "length_m" << YAML::Value << segment->length_m;
      out << YAML::Key << "landmark_count" << YAML::Value << segment->landmarks.size();
      out << YAML::Key << "file" << YAML::Value << name;
      out << YAML::Key << "file_bytes" << YAML::Value << bytes.size();
      out << YAML::Key << "file_crc32" << YAML::Value << index_crc32(bytes);
      if (channels) {
        out << YAML::Key << "channels" << YAML::Value << YAML::BeginSeq;
        for (std::size_t c = 1; c <= segment->extra_channels.size(); ++c) {
          const std::string cname = "edge_" + std::to_string(e.id) + "_c" + std::to_string(c) + ".g" +
                                    std::to_string(generation) + ".lmk";
          const std::vector<std::uint8_t> cbytes = encode_landmarks(segment->extra_channels[c - 1]);
          write_map_file(dir / cname, cbytes);
          written.insert(cname);
          out << YAML::Flow << YAML::BeginMap;
          out << YAML::Key << "descriptor_type" << YAML::Value << map.descriptor_types()[c];
          out << YAML::Key << "landmark_count" << YAML::Value << segment->extra_channels[c - 1].size();
          out << YAML::Key << "file" << YAML::Value << cname;
          out << YAML::Key << "file_bytes" << YAML::Value << cbytes.size();
          out << YAML::Key << "file_crc32" << YAML::Value << index_crc32(cbytes);
          out << YAML::EndMap;
        }
        out << YAML::EndSeq;
      }
    } else {
      const auto& path = std::get<PathFollowingEdge>(e.kind);
      out << YAML::Key << "kind" << YAML::Value << kKindPath;
      out << YAML::Key << "length_m" << YAML::Value << path.length_m;
      out << YAML::Key << "parameters" << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const auto& [key, value] : path.parameters) out << YAML::Key << key << YAML::Value << value;
      out << YAML::EndMap;
      if (!path.appearance.empty()) {
        out << YAML::Key << "appearance" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (const PathGaussian& g : path.appearance) {
          out << YAML::BeginMap << YAML::Key << "weight" << YAML::Value << g.weight;
          out << YAML::Key << "mean_hsv" << YAML::Value;
          emit_numbers(out, g.mean_hsv);
          out << YAML::Key << "cov_hsv" << YAML::Value;
          emit_numbers(out, g.cov_hsv);
          out << YAML::EndMap;
        }
        out << YAML::EndSeq;
      }
      if (path.end_azimuth_rad) out << YAML::Key << "end_azimuth_rad" << YAML::Value << *path.end_azimuth_rad;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  if (!out.good()) throw MapIoError(dir / kIndexFileName, -1, "YAML emitter: " + out.GetLastError());

  std::string text = "# exabot topological map index (thesis Ch. 5 and 7). Checksummed: edit with care.\n";
  text += out.c_str();
  text += "\n";
  text += kChecksumPrefix + hex32(crc32(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()))) + "\n";
  write_map_file(dir / kIndexFileName,
                 std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));

  // The new index is durable: files of older generations are garbage now.
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool old_landmarks = std::regex_match(name, landmark_file_pattern()) && written.count(name) == 0;
    const bool stale_tmp = name.find(".tmp.") != std::string::npos || name.ends_with(".tmp");  // a crashed save's
    if (old_landmarks || stale_tmp) fs::remove(entry.path(), ec);
  }
}

namespace {

// The index's YAML after its last-line checksum is checked.
YAML::Node read_checked_index(const fs::path& index_path) {
  const std::vector<std::uint8_t> raw = read_file(index_path);
  const std::string text(raw.begin(), raw.end());

  // Last line: "# crc32: xxxxxxxx" over every byte before it.
  if (text.empty() || text.back() != '\n') throw MapFormatError(index_path, -1, "index does not end with a newline");
  const std::size_t last_line = text.rfind('\n', text.size() - 2);
  const std::size_t body_end = last_line == std::string::npos ? 0 : last_line + 1;
  const std::string checksum_line = text.substr(body_end, text.size() - 1 - body_end);
  const std::string prefix = kChecksumPrefix;
  if (checksum_line.size() != prefix.size() + 8 || checksum_line.compare(0, prefix.size(), prefix) != 0 ||
      checksum_line.find_first_not_of("0123456789abcdef", prefix.size()) != std::string::npos) {
    throw MapFormatError(index_path, -1, "missing or malformed last line '# crc32: xxxxxxxx'");
  }
  const std::string body = text.substr(0, body_end);
  const std::uint32_t stored = static_cast<std::uint32_t>(std::stoul(checksum_line.substr(prefix.size()), nullptr, 16));
  if (stored != crc32(std::span(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()))) {
    throw MapFormatError(index_path, -1, "index checksum mismatch (file corrupted or edited)");
  }

  YAML::Node root;
  try {
    root = YAML::Load(body);
  } catch (const YAML::Exception& e) {
    throw MapFormatError(index_path, -1, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw MapFormatError(index_path, -1, "top level is not a mapping");
  return root;
}

}  // namespace

MapIndexSummary read_index_summary(const fs::path& dir) {
  const fs::path index_path = dir / kIndexFileName;
  const YAML::Node root = read_checked_index(index_path);
  MapIndexSummary summary;
  summary.format_version = field<std::uint32_t>(root, "format_version", "index", index_path);
  summary.generation = field<std::uint64_t>(root, "generation", "index", index_path);
  const YAML::Node edges = root["edges"];
  if (!edges || !edges.IsSequence()) throw MapFormatError(index_path, -1, "'edges' must be a sequence");
  try {
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const YAML::Node y = edges[i];
      const std::string where = "edges[" + std::to_string(i) + "]";
      if (!y["file"]) continue;  // a path-following edge
      std::vector<std::string>& files = summary.landmark_files[field<EdgeId>(y, "id", where, index_path)];
      files.push_back(field<std::string>(y, "file", where, index_path));
      if (const YAML::Node list = y["channels"]; list && list.IsSequence()) {
        for (std::size_t c = 0; c < list.size(); ++c) {
          files.push_back(field<std::string>(list[c], "file", where + ".channels[" + std::to_string(c) + "]", index_path));
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw MapFormatError(index_path, -1, std::string("bad YAML content: ") + e.what());
  }
  return summary;
}

TopologicalMap load_map(const fs::path& dir) {
  const fs::path index_path = dir / kIndexFileName;
  const YAML::Node root = read_checked_index(index_path);
  const auto version = field<std::uint32_t>(root, "format_version", "index", index_path);
  if (version < kIndexFormatVersionOneChannel || version > kIndexFormatVersion) {
    throw MapFormatError(index_path, -1, "unsupported format_version " + std::to_string(version) + " (this build reads " +
                                             std::to_string(kIndexFormatVersionOneChannel) + " to " +
                                             std::to_string(kIndexFormatVersion) + ")");
  }
  const auto descriptor_bytes = field<std::uint32_t>(root, "descriptor_bytes", "index", index_path);
  if (descriptor_bytes != kDescriptorBytes) {
    throw MapFormatError(index_path, -1, "descriptor_bytes " + std::to_string(descriptor_bytes) + ", expected " +
                                             std::to_string(kDescriptorBytes));
  }
  TopologicalMap map;
  try {
    map.set_descriptor_type(field<std::string>(root, "descriptor_type", "index", index_path));
    if (version >= kIndexFormatVersionChannels) {
      const auto types = field<std::vector<std::string>>(root, "descriptor_types", "index", index_path);
      if (types.empty() || types.front() != map.descriptor_type()) {
        throw MapFormatError(index_path, -1, "descriptor_types must start with descriptor_type");
      }
      map.set_descriptor_types(types);
    }
    const std::size_t extra_channels = map.descriptor_types().size() - 1;
    const YAML::Node nodes = root["nodes"];
    const YAML::Node edges = root["edges"];
    if (!nodes || !nodes.IsSequence()) throw MapFormatError(index_path, -1, "'nodes' must be a sequence");
    if (!edges || !edges.IsSequence()) throw MapFormatError(index_path, -1, "'edges' must be a sequence");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const std::string where = "nodes[" + std::to_string(i) + "]";
      map.insert_node(Node{field<NodeId>(nodes[i], "id", where, index_path),
                           field<std::string>(nodes[i], "name", where, index_path)});
    }
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const YAML::Node y = edges[i];
      const std::string where = "edges[" + std::to_string(i) + "]";
      Edge edge;
      edge.id = field<EdgeId>(y, "id", where, index_path);
      edge.from = field<NodeId>(y, "from", where, index_path);
      edge.to = field<NodeId>(y, "to", where, index_path);
      const auto kind = field<std::string>(y, "kind", where, index_path);
      if (kind == kKindSegment) {
        LandmarkSegment segment;
        segment.azimuth_rad = field<double>(y, "azimuth_rad", where, index_path);
        segment.length_m = field<double>(y, "length_m", where, index_path);
        segment.landmarks = load_landmarks(dir, y, where, index_path, segment.length_m);
        if (extra_channels > 0) {
          const YAML::Node list = y["channels"];
          if (!list || !list.IsSequence() || list.size() != extra_channels) {
            throw MapFormatError(index_path, -1, where + ": 'channels' must list " + std::to_string(extra_channels) +
                                                     " descriptor channels");
          }
          for (std::size_t c = 0; c < extra_channels; ++c) {
            const std::string cwhere = where + ".channels[" + std::to_string(c) + "]";
            if (field<std::string>(list[c], "descriptor_type", cwhere, index_path) != map.descriptor_types()[c + 1]) {
              throw MapFormatError(index_path, -1, cwhere + ": descriptor_type differs from descriptor_types");
            }
            segment.extra_channels.push_back(load_landmarks(dir, list[c], cwhere, index_path, segment.length_m));
          }
        }
        edge.kind = std::move(segment);
      } else if (kind == kKindPath) {
        PathFollowingEdge path;
        path.length_m = field<double>(y, "length_m", where, index_path);
        const YAML::Node parameters = y["parameters"];
        if (parameters) {
          if (!parameters.IsMap()) throw MapFormatError(index_path, -1, where + ": 'parameters' must be a mapping");
          for (const auto& kv : parameters) {
            const auto key = kv.first.as<std::string>();
            path.parameters[key] = field<double>(parameters, key, where + ".parameters", index_path);
          }
        }
        load_path_hybrid_fields(y, version, where, index_path, path);
        edge.kind = std::move(path);
      } else {
        throw MapFormatError(index_path, -1, where + ": unknown kind '" + kind + "'");
      }
      map.insert_edge(std::move(edge));
    }
    map.validate();
  } catch (const MapError& e) {
    throw MapFormatError(index_path, -1, e.what());
  } catch (const YAML::Exception& e) {
    throw MapFormatError(index_path, -1, std::string("bad YAML content: ") + e.what());
  }
  return map;
}

}  // namespace exabot::maps
