// synil_curate's HDF5 outputs (hdf5_curation.h), libhdf5 in a forked child for each.
#include "synil/io/hdf5_curation.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "hdf5_direct.h"
#include "hdf5_file.h"
#include "isolated_read.h"
#include "synil/core/errors.h"

namespace synil {
namespace {

// A write can take far longer than a string read; still an end to one that loops.
constexpr double kWriteTimeLimitSeconds = 600.0;

std::string isolated(const std::string& path, const std::function<std::string()>& work) {
  const detail::IsolatedResult r = detail::runIsolated(work, kWriteTimeLimitSeconds);
  if (r.outcome == detail::IsolatedResult::kInputError) throw InputError(r.bytes);
  if (r.outcome != detail::IsolatedResult::kOk)
    throw InputError(path + ": libhdf5 failed on this file (" + r.why +
                     "); it is damaged or not an HDF5 file synil can read");
  return r.bytes;
}

std::vector<std::string> demoNamesDirect(const std::string& path, const std::string& filterKey) {
  h5::File f = h5::openRead(path);
  h5::Id data = h5::openGroup(f, "data");
  std::vector<std::string> demos;
  for (const std::string& name : h5::children(data.get()))
    if (h5::isGroup(data.get(), name)) demos.push_back(name);
  std::sort(demos.begin(), demos.end(), detail::demoNameLess);
  if (filterKey.empty()) return demos;
  const std::string key = "mask/" + filterKey;
  if (!h5::exists(f.id.get(), key)) throw InputError(path + ": no filter key '" + key + "'");
  const std::vector<std::string> listed = h5::readStrings(f, key);
  const std::set<std::string> keep(listed.begin(), listed.end());
  demos.erase(std::remove_if(demos.begin(), demos.end(),
                             [&](const std::string& d) { return !keep.count(d); }),
              demos.end());
  return demos;
}

// ---- the D4RL copy ----

struct Copy {
  const std::string& input;
  hsize_t rows;  // of observations
  const std::vector<RowSpan>& spans;
  hsize_t keptRows;
};

bool variableLength(hid_t type) {
  return H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tis_variable_str(type) > 0 ||
         H5Tdetect_class(type, H5T_REFERENCE) > 0;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what + " failed");
}

void copyAttributes(hid_t from, hid_t to, const std::string& where) {
  struct Target {
    hid_t to;
    const std::string* where;
  } target{to, &where};
  check(H5Aiterate2(
            from, H5_INDEX_NAME, H5_ITER_INC, nullptr,
            [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
              const Target& t = *static_cast<Target*>(data);
              h5::Id attr(H5Aopen(loc, name, H5P_DEFAULT));
              h5::Id fileType(H5Aget_type(attr.get()));
              h5::Id memType(H5Tget_native_type(fileType.get(), H5T_DIR_DEFAULT));
              if (!memType.valid()) memType = h5::Id(H5Tcopy(fileType.get()));
              h5::Id space(H5Aget_space(attr.get()));
              const hssize_t points = H5Sget_simple_extent_npoints(space.get());
              if (!attr.valid() || !memType.valid() || !space.valid() || points < 0) return -1;
              std::vector<char> buffer(H5Tget_size(memType.get()) *
                                       std::max<hsize_t>(1, static_cast<hsize_t>(points)));
              if (H5Aread(attr.get(), memType.get(), buffer.data()) < 0) return -1;
              h5::Id copy(
                  H5Acreate2(t.to, name, fileType.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
              const herr_t written =
                  copy.valid() ? H5Awrite(copy.get(), memType.get(), buffer.data()) : -1;
              if (variableLength(memType.get()))
                H5Dvlen_reclaim(memType.get(), space.get(), H5P_DEFAULT, buffer.data());
              return written < 0 ? -1 : 0;
            },
            &target),
        "copying the attributes of " + where);
}

void copySlicedDataset(const Copy& c, hid_t from, hid_t to, const std::string& name,
                       const std::string& where) {
  h5::Id dataset(H5Dopen2(from, name.c_str(), H5P_DEFAULT));
  h5::Id type(H5Dget_type(dataset.get()));
  h5::Id space(H5Dget_space(dataset.get()));
  if (variableLength(type.get()))
    throw InputError(c.input + ": per-step dataset '" + where +
                     "' holds variable-length values; synil_curate slices fixed-size ones only");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  hsize_t rowBytes = H5Tget_size(type.get());
  for (int d = 1; d < rank; ++d) rowBytes *= dims[d];
  // The file's own type as the memory type: no conversion, the bytes as stored.
  std::vector<unsigned char> all(rowBytes * c.rows), kept(rowBytes * c.keptRows);
  check(H5Dread(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data()),
        c.input + ": reading '" + where + "'");
  hsize_t at = 0;
  for (const RowSpan& s : c.spans) {
    std::copy_n(all.begin() + s.first * rowBytes, s.count * rowBytes, kept.begin() + at);
    at += s.count * rowBytes;
  }
  dims[0] = c.keptRows;
  h5::Id outSpace(H5Screate_simple(rank, dims.data(), nullptr));
  h5::Id out(H5Dcreate2(to, name.c_str(), type.get(), outSpace.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT));
  if (!out.valid()) throw std::runtime_error("creating '" + where + "' failed");
  check(H5Dwrite(out.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, kept.data()),
        "writing '" + where + "'");
  copyAttributes(dataset.get(), out.get(), where);
}

void copyGroup(const Copy& c, hid_t from, hid_t to, const std::string& prefix) {
  for (const std::string& name : h5::children(from)) {
    const std::string where = prefix + name;
    h5::Id object(H5Oopen(from, name.c_str(), H5P_DEFAULT));
    if (!object.valid()) throw InputError(c.input + ": cannot open '" + where + "'");
    const H5I_type_t kind = H5Iget_type(object.get());
    if (kind == H5I_GROUP) {
      h5::Id group = h5::createGroup(to, name);
      copyAttributes(object.get(), group.get(), where);
      copyGroup(c, object.get(), group.get(), where + "/");
      continue;
    }
    if (kind == H5I_DATASET) {
      h5::Id space(H5Dget_space(object.get()));
      const int rank = H5Sget_simple_extent_ndims(space.get());
      std::vector<hsize_t> dims(std::max(rank, 0));
      if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
      if (rank > 0 && dims[0] == c.rows) {
        copySlicedDataset(c, from, to, name, where);
        continue;
      }
    }
    check(H5Ocopy(from, name.c_str(), to, name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          "copying '" + where + "'");
  }
}

void writeD4rlRowsDirect(const std::string& input, const std::string& output,
                         const std::vector<RowSpan>& spans) {
  h5::File in = h5::openRead(input);
  const std::vector<hsize_t> dims = h5::shape(in, "observations");
  const hsize_t rows = dims.empty() ? 0 : dims[0];
  hsize_t kept = 0;
  for (const RowSpan& s : spans) {
    if (s.first < 0 || s.count < 0 || static_cast<hsize_t>(s.first + s.count) > rows)
      throw InputError(input + ": rows " + std::to_string(s.first) + ".." +
                       std::to_string(s.first + s.count - 1) + " are outside its " +
                       std::to_string(rows) + " rows of 'observations'");
    kept += static_cast<hsize_t>(s.count);
  }
  h5::PartialFile partial(output);
  const hid_t root = partial.file().id.get();
  const Copy c{input, rows, spans, kept};
  h5::Id inRoot(H5Gopen2(in.id.get(), "/", H5P_DEFAULT));
  copyAttributes(inRoot.get(), root, "/");
  copyGroup(c, inRoot.get(), root, "");
  partial.commit();
}

}  // namespace

std::vector<std::string> robomimicDemoNames(const std::string& path, const std::string& filterKey) {
  std::vector<std::string> names;
  if (!detail::stringsFromBytes(
          isolated(path, [&] { return detail::stringsToBytes(demoNamesDirect(path, filterKey)); }),
          &names))
    throw InputError(path + ": the demo listing came back truncated");
  return names;
}

void addRobomimicFilterKey(const std::string& path, const std::string& key,
                           const std::vector<std::string>& demos) {
  isolated(path, [&]() -> std::string {
    h5::File f = h5::openRead(path);  // the checks, and libhdf5 quiet
    f.id.reset();
    f.id = h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    if (!f.id.valid()) throw InputError(path + ": cannot open for writing");
    for (const std::string& demo : demos)
      if (!h5::isGroup(f.id.get(), "data/" + demo))
        throw InputError(path + ": '" + demo + "' is not a demo of data/");
    if (h5::exists(f.id.get(), "mask/" + key))
      throw InputError(path + ": mask/" + key +
                       " exists already; choose another --mask-name (or remove it)");
    h5::Id mask = h5::isGroup(f.id.get(), "mask") ? h5::openGroup(f, "mask")
                                                  : h5::createGroup(f.id.get(), "mask");
    h5::writeStrings(mask.get(), key, demos);
    mask.reset();
    check(H5Fflush(f.id.get(), H5F_SCOPE_GLOBAL), path + ": flush");
    return "";
  });
}

void writeD4rlRows(const std::string& input, const std::string& output,
                   const std::vector<RowSpan>& spans) {
  isolated(input, [&]() -> std::string {
    writeD4rlRowsDirect(input, output, spans);
    return "";
  });
}

}  // namespace synil
