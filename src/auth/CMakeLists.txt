# Ed25519 signatures of commands (libsodium), key files, the daemon's command check.
p3dx_add_library(auth SOURCES command_auth.cpp
  PUBLIC_DEPS p3dx::lcmtypes
  PRIVATE_DEPS p3dx::io PkgConfig::SODIUM)
