// recover(): a truncated or partly damaged file in, a complete indexed file out.
#include "common/mcap/mcap.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>

namespace ece::mcap {

Result<RecoverReport> recover(const std::string& in, const std::string& out, const RecoverOptions& how) {
  using R = Result<RecoverReport>;
  if (out.empty()) return R::fail("mcap recover: the output path is empty");
  auto reader = Reader::open(in);
  if (!reader) return R::fail(reader.error());
  struct stat a {
  }, b{};
  if (::stat(in.c_str(), &a) != 0) return R::fail(in + ": cannot stat (" + std::strerror(errno) + ")");
  if (::stat(out.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
    return R::fail("mcap recover: " + in + " and " + out + " are the same file");
  }
  Reader& r = *reader;

  RecoverReport report;
  report.input_truncated = r.truncated();
  report.bytes_dropped = r.truncated() ? std::uint64_t(a.st_size) - r.readableEnd() : 0;

  // Written beside the target and renamed when complete: a failed recovery leaves no
  // half-written file under the name a user would open.
  const std::string partial = out + ".partial";
  WriterOptions options;
  options.profile = r.header().profile;
  options.library = !how.library.empty()         ? how.library
                    : r.header().library.empty() ? "ece_mcap recover"
                                                 : r.header().library + " (recovered by ece_mcap)";
  if (!r.chunkIndexes().empty()) {
    const std::string& c = r.chunkIndexes().front().compression;
    options.compression = c == "lz4" ? Compression::kLz4 : c.empty() ? Compression::kNone : Compression::kZstd;
  }
  auto writer = Writer::open(partial, options);
  if (!writer) return R::fail(writer.error());
  Writer& w = *writer;
  auto fail = [&](const Status& s) {
    (void)w.close();
    std::remove(partial.c_str());
    return R::fail(s);
  };

  std::set<std::uint16_t> schema_ids;
  for (const auto& [id, schema] : r.schemas()) {
    if (Status s = w.addSchema(schema); !s) return fail(s);
    schema_ids.insert(id);
  }
  for (const auto& [id, channel] : r.channels()) {
    Channel c = channel;
    // A schema lost with a damaged chunk: the channel stays readable, without its schema.
    if (c.schema_id != 0 && !schema_ids.count(c.schema_id)) {
      report.problems.push_back("channel " + std::to_string(id) + " ('" + c.topic + "'): schema " +
                                std::to_string(c.schema_id) + " was lost; written without a schema");
      c.schema_id = 0;
    }
    if (Status s = w.addChannel(c); !s) return fail(s);
  }

  Status write_status = Status::ok();
  ReadOptions read_options;
  read_options.skip_bad_chunks = true;
  Status read_status = r.forEachMessage(
      [&](const Channel&, const Message& m) {
        if (!write_status) return;
        write_status = w.write(m);
        if (write_status) ++report.messages_kept;
      },
      read_options);
  if (!write_status) return fail(write_status);
  if (!read_status) return fail(read_status);

  report.problems.insert(report.problems.end(), r.skipped().begin(), r.skipped().end());
  const std::set<std::uint64_t> bad_chunks(r.skippedChunks().begin(), r.skippedChunks().end());
  for (const auto& c : r.chunkIndexes()) {
    if (bad_chunks.count(c.chunk_start_offset)) {
      ++report.chunks_dropped;
      report.bytes_dropped += c.chunk_length;
    } else {
      ++report.chunks_kept;
    }
  }
  for (const auto& m : r.metadata()) {
    if (Status s = w.addMetadata(m.name, m.metadata); !s) return fail(s);
  }
  for (const auto& m : how.add_metadata) {
    if (Status s = w.addMetadata(m.name, m.metadata); !s) return fail(s);
  }
  for (const auto& index : r.attachments()) {
    auto att = r.readAttachment(index);
    if (!att) {
      report.problems.push_back(att.error());
      continue;
    }
    if (Status s = w.addAttachment(*att); !s) return fail(s);
  }
  if (Status s = w.close(); !s) {
    std::remove(partial.c_str());
    return R::fail(s);
  }
  if (std::rename(partial.c_str(), out.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial.c_str());
    return R::fail(out + ": cannot rename " + partial + " to it (" + why + ")");
  }
  return R::ok(std::move(report));
}

}  // namespace ece::mcap
