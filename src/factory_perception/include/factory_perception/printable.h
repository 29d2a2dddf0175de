// Text from an input, fit for a one-line error message (ROS-free, header-only).
#ifndef FACTORY_PERCEPTION_PRINTABLE_H
#define FACTORY_PERCEPTION_PRINTABLE_H

#include <cstdio>
#include <string>

namespace factory_perception
{
// At most `max_chars` of `text`, control and non-ASCII bytes as \xNN, "..." when cut: a
// hostile header or encoding name never breaks the message over lines.
inline std::string printable(const std::string& text, std::size_t max_chars = 40)
{
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i)
  {
    if (i == max_chars)
      return out + "...";
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F)
      out += static_cast<char>(c);
    else
    {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02X", c);
      out += hex;
    }
  }
  return out;
}

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_PRINTABLE_H
