#pragma once
/// @file
/// Introspection of encoded telemetry messages for tools (p3spy, scripts): the p3dx type of a
/// message by its fingerprint, its fields by name, and JSON.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace p3dx::telemetry {

/// One decoded field: its name and its value as JSON (a number, true/false, a string or an
/// array; a NaN or infinite number is written as null).
struct DecodedField {
  std::string name;  ///< field name as in the .lcm file
  std::string json;  ///< value as JSON text
};

/// A decoded message.
struct DecodedMessage {
  std::string type;                  ///< LCM type name, "p3dx.state_t"
  std::vector<DecodedField> fields;  ///< in .lcm order
};

/// The LCM type name ("p3dx.state_t", ...) of the p3dx message whose fingerprint starts the
/// @p size bytes at @p data; nullptr when it is not one of ours (a foreign type) or too short.
const char* p3dxTypeName(const void* data, std::size_t size) noexcept;

/// Decodes a p3dx message into its fields. Returns false when the bytes are not a complete
/// message of a p3dx type (foreign fingerprint, truncated or malformed). Does not throw except
/// std::bad_alloc.
bool decodeFields(const void* data, std::size_t size, DecodedMessage& out);

/// The fields as a JSON object, {"utime":1,...}.
std::string fieldsToJson(const std::vector<DecodedField>& fields);

/// @p text as a JSON string literal (quoted, escaped).
std::string jsonString(const std::string& text);

/// @p text safe to print on a terminal: every byte outside printable ASCII (control characters
/// such as ESC, DEL, and bytes >= 0x80) written as \xNN, and a backslash as \\. Channel names
/// come from the network: an "ESC[2J" in one must not reach the terminal.
std::string printable(const std::string& text);

/// @p value as a JSON number (shortest round-trip form; null for NaN and infinities).
std::string jsonNumber(double value);

/// One JSON line for a message received at @p t_us on @p channel (p3spy --follow):
/// {"channel":..,"timestamp_us":..,"type":"p3dx.state_t","msg":{..}}; a p3dx message that does
/// not decode gets "error" and "size", a foreign one a null type, its "fingerprint" and "size".
std::string messageJsonLine(const std::string& channel, std::int64_t t_us, const void* data,
                            std::size_t size);

}  // namespace p3dx::telemetry
