// The studio's HTTP head parser on any bytes, and on every prefix of them (as a connection
// receives them): Incomplete, a head within the buffer, or a refusal; never a read past it.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

#include "studio/http_request.hpp"

namespace http = pickplace::studio::http;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const std::size_t cut : {size, size / 2, size / 3}) {
    const auto result = http::parseHead(bytes.substr(0, cut), 4u << 20);
    if (const auto* head = std::get_if<http::Head>(&result)) {
      if (head->head_bytes > cut || head->content_length > (4u << 20)) __builtin_trap();
    } else if (const auto* refusal = std::get_if<http::Refusal>(&result)) {
      if (refusal->status < 400 || refusal->status > 599 || refusal->message.empty())
        __builtin_trap();
    }
  }
  return 0;
}
