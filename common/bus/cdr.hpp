#pragma once
// CDR encoding of generated message types: XCDR1 (plain CDR), little endian, with the
// 4-byte encapsulation header 00 01 00 00 — what Fast DDS 2.9, Cyclone DDS 0.10 and ROS 2
// all read for @final types.

#include "common/bus/participant.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstdint>
#include <new>
#include <string>
#include <vector>

namespace ece::bus {

// Bytes msg takes encoded, encapsulation header included (the body is aligned from its own
// start, as fastcdr does after the header).
template <class T>
std::size_t cdrSize(const T& msg) {
  return 4 + T::getCdrSerializedSize(msg);
}

// Serializes into dst (capacity bytes) and returns the sample length, 0 when it does not fit.
template <class T>
std::size_t serializeTo(const T& msg, std::uint8_t* dst, std::size_t capacity) {
  eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(dst), capacity);
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.serialize_encapsulation();
    msg.serialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;
  }
  return cdr.getSerializedDataLength();
}

// Serializes into `buf` (grown when too small, never shrunk, so a reused buffer costs no
// allocation) and returns the sample length.
template <class T>
std::size_t serializeInto(const T& msg, std::vector<std::uint8_t>& buf) {
  const std::size_t bound = cdrSize(msg);
  if (buf.size() < bound) buf.resize(bound);
  return serializeTo(msg, buf.data(), buf.size());
}

// A message serialized by the backend straight into the vendor's payload (RawWriter::write).
template <class T>
class CdrEncoder final : public SampleEncoder {
 public:
  explicit CdrEncoder(const T& msg) : msg_(msg), size_(cdrSize(msg)) {}
  std::size_t maxSize() const override { return size_; }
  std::size_t encode(std::uint8_t* dst, std::size_t capacity) const override {
    return capacity < size_ ? 0 : serializeTo(msg_, dst, capacity);
  }

 private:
  const T& msg_;
  std::size_t size_;  // computed once: walking a nested message is not free
};

template <class T>
std::vector<std::uint8_t> toCdr(const T& msg) {
  std::vector<std::uint8_t> buf;
  buf.resize(serializeInto(msg, buf));
  return buf;
}

// Decodes `size` bytes into `out`. Returns "" on success, else why the bytes are not a T.
template <class T>
std::string fromCdr(const std::uint8_t* data, std::size_t size, T& out) {
  if (size < 4) return "sample of " + std::to_string(size) + " bytes has no encapsulation header";
  if (data[0] != 0 || data[1] > 1) {
    return "unsupported encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
           " (expected plain CDR, XCDR1)";
  }
  try {
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size);
    eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    out.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    return std::string("malformed CDR: ") + e.what();
  } catch (const std::bad_alloc&) {
    return "malformed CDR: a sequence length exceeds available memory";
  } catch (const std::length_error&) {
    return "malformed CDR: a sequence length is too large";
  }
  return "";
}

}  // namespace ece::bus
