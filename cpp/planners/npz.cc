#include "dexplore/planners/npz.h"

#include <zip.h>

#include <cstring>
#include <memory>
#include <stdexcept>

namespace dexplore {

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;  // ReadNpz bounds every shape, so this cannot overflow
  return n;
}

namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("policy file '" + path + "': " + what +
                              "; pass a .npz written by `dexplore train marvel` (or np.savez)");
}

// The value of `key` in the .npy header dict, e.g. 'descr': '<f4' -> <f4.
std::string HeaderValue(const std::string& header, const std::string& key) {
  const size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) return "";
  size_t v = header.find(':', k);
  if (v == std::string::npos) return "";
  ++v;
  while (v < header.size() && header[v] == ' ') ++v;
  if (v >= header.size()) return "";
  if (header[v] == '\'') {
    const size_t end = header.find('\'', v + 1);
    return end == std::string::npos ? "" : header.substr(v + 1, end - v - 1);
  }
  if (header[v] == '(') {
    const size_t end = header.find(')', v);
    return end == std::string::npos ? "" : header.substr(v + 1, end - v - 1);
  }
  const size_t end = header.find_first_of(",}", v);
  return header.substr(v, end == std::string::npos ? std::string::npos : end - v);
}

NpyArray ParseNpy(const std::string& path, const std::string& name, const std::vector<uint8_t>& bytes) {
  const std::string where = "member '" + name + "'";
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) Fail(path, where + " is not a .npy array");
  const int major = bytes[6];
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = bytes[8] | (static_cast<size_t>(bytes[9]) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) Fail(path, where + " is truncated");
    header_len = bytes[8] | (static_cast<size_t>(bytes[9]) << 8) | (static_cast<size_t>(bytes[10]) << 16) |
                 (static_cast<size_t>(bytes[11]) << 24);
    offset = 12;
  } else {
    Fail(path, where + " has .npy format version " + std::to_string(major) + " (1-3 supported)");
  }
  if (offset + header_len > bytes.size()) Fail(path, where + " is truncated");
  const std::string header(reinterpret_cast<const char*>(bytes.data() + offset), header_len);
  const std::string descr = HeaderValue(header, "descr");
  if (HeaderValue(header, "fortran_order") != "False") Fail(path, where + " is in Fortran order");
  NpyArray array;
  const size_t payload = bytes.size() - offset - header_len;
  std::string shape = HeaderValue(header, "shape");
  size_t pos = 0;
  while (pos < shape.size()) {
    const size_t comma = shape.find(',', pos);
    std::string item = shape.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    item.erase(0, item.find_first_not_of(' '));
    if (!item.empty()) {
      try {
        array.shape.push_back(std::stoll(item));
      } catch (const std::exception&) {
        Fail(path, where + " has an unreadable shape (" + shape + ")");
      }
      if (array.shape.back() < 0) Fail(path, where + " has a negative dimension");
      // Every dimension is bounded by the payload (a zero dimension aside), so the product cannot overflow.
      if (array.shape.back() > static_cast<int64_t>(payload)) Fail(path, where + " has a shape larger than its data");
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  size_t item_size = 0;
  if (descr == "<f4" || descr == "<i4") item_size = 4;
  else if (descr == "<f8" || descr == "<i8") item_size = 8;
  else Fail(path, where + " has dtype '" + descr + "' (float32/64 or int32/64 little-endian supported)");
  // The element count, checked against the payload one dimension at a time (no overflow).
  int64_t n = 1;
  for (int64_t d : array.shape) {
    if (d != 0 && n > static_cast<int64_t>(payload) / d) Fail(path, where + " has a shape larger than its data");
    n *= d;
  }
  const uint8_t* data = bytes.data() + offset + header_len;
  if (static_cast<int64_t>(payload) != n * static_cast<int64_t>(item_size))
    Fail(path, where + " holds " + std::to_string(payload) + " data bytes, its shape needs " +
                   std::to_string(n * static_cast<int64_t>(item_size)));
  array.data.resize(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t* p = data + i * static_cast<int64_t>(item_size);
    if (descr == "<f4") {
      float v;
      std::memcpy(&v, p, 4);
      array.data[static_cast<size_t>(i)] = v;
    } else if (descr == "<f8") {
      double v;
      std::memcpy(&v, p, 8);
      array.data[static_cast<size_t>(i)] = static_cast<float>(v);
    } else if (descr == "<i4") {
      int32_t v;
      std::memcpy(&v, p, 4);
      array.data[static_cast<size_t>(i)] = static_cast<float>(v);
    } else {
      int64_t v;
      std::memcpy(&v, p, 8);
      array.data[static_cast<size_t>(i)] = static_cast<float>(v);
    }
  }
  return array;
}

constexpr zip_int64_t kMaxNpzMembers = 256;
constexpr zip_uint64_t kMaxNpzBytes = zip_uint64_t{64} << 20;  // a policy is tens of kB

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};

}  // namespace

std::map<std::string, NpyArray> ReadNpz(const std::string& path) {
  int error = 0;
  std::unique_ptr<zip_t, ZipCloser> archive(zip_open(path.c_str(), ZIP_RDONLY, &error));
  if (!archive) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, error);
    const std::string why = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    if (error == ZIP_ER_NOENT || error == ZIP_ER_OPEN) Fail(path, "cannot be opened (" + why + ")");
    Fail(path, "is not a .npz archive (" + why + ")");
  }
  std::map<std::string, NpyArray> arrays;
  const zip_int64_t entries = zip_get_num_entries(archive.get(), 0);
  if (entries > kMaxNpzMembers) Fail(path, "has " + std::to_string(entries) + " members (at most " +
                                               std::to_string(kMaxNpzMembers) + ")");
  zip_uint64_t total = 0;
  for (zip_int64_t i = 0; i < entries; ++i) {
    zip_stat_t st;
    if (zip_stat_index(archive.get(), static_cast<zip_uint64_t>(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME) ||
        !(st.valid & ZIP_STAT_SIZE) || st.name == nullptr)
      Fail(path, "has an unreadable entry");
    std::string name = st.name;
    if (name.size() < 4 || name.substr(name.size() - 4) != ".npy") continue;
    // A small archive can inflate to a huge one: bound what is unpacked before allocating it.
    total += st.size;
    if (st.size > kMaxNpzBytes || total > kMaxNpzBytes)
      Fail(path, "unpacks to more than " + std::to_string(kMaxNpzBytes >> 20) + " MiB");
    std::vector<uint8_t> bytes(static_cast<size_t>(st.size));
    zip_file_t* file = zip_fopen_index(archive.get(), static_cast<zip_uint64_t>(i), 0);
    if (file == nullptr) Fail(path, "member '" + name + "' cannot be read");
    const zip_int64_t got = bytes.empty() ? 0 : zip_fread(file, bytes.data(), bytes.size());
    zip_fclose(file);
    if (got != static_cast<zip_int64_t>(bytes.size())) Fail(path, "member '" + name + "' is corrupt (short read)");
    name.resize(name.size() - 4);
    arrays[name] = ParseNpy(path, name, bytes);
  }
  if (arrays.empty()) Fail(path, "holds no .npy arrays");
  return arrays;
}

void WriteNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays) {
  int error = 0;
  std::unique_ptr<zip_t, ZipCloser> archive(zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error));
  if (!archive) throw std::runtime_error("WriteNpz: cannot create '" + path + "'");
  std::vector<std::vector<uint8_t>> buffers;  // libzip reads the sources at zip_close
  buffers.reserve(arrays.size());
  for (const auto& [name, array] : arrays) {
    std::string shape = "(";
    for (int64_t d : array.shape) shape += std::to_string(d) + ", ";
    if (array.shape.size() > 1) shape.resize(shape.size() - 2);
    else if (array.shape.size() == 1) shape.resize(shape.size() - 1);
    shape += ")";
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::vector<uint8_t> bytes = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, static_cast<uint8_t>(header.size() & 0xFF),
                                  static_cast<uint8_t>(header.size() >> 8)};
    bytes.insert(bytes.end(), header.begin(), header.end());
    const size_t start = bytes.size();
    bytes.resize(start + array.data.size() * 4);
    if (!array.data.empty()) std::memcpy(bytes.data() + start, array.data.data(), array.data.size() * 4);
    buffers.push_back(std::move(bytes));
    zip_source_t* source = zip_source_buffer(archive.get(), buffers.back().data(), buffers.back().size(), 0);
    if (source == nullptr || zip_file_add(archive.get(), (name + ".npy").c_str(), source, ZIP_FL_OVERWRITE) < 0) {
      if (source != nullptr) zip_source_free(source);
      throw std::runtime_error("WriteNpz: cannot add '" + name + "' to '" + path + "'");
    }
  }
  zip_t* raw = archive.release();
  if (zip_close(raw) != 0) {
    zip_discard(raw);
    throw std::runtime_error("WriteNpz: cannot write '" + path + "'");
  }
}

}  // namespace dexplore
