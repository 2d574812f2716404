#pragma once
// Exceptions thrown at library boundaries (config, files, arguments). Hot paths return status
// values instead (DESIGN.md, "Errors").
#include <stdexcept>
#include <string>

namespace asvnav {

/// Base of every asvnav exception.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A configuration file or value is wrong (CLI exit code 2).
class ConfigError : public Error {
public:
  using Error::Error;
};

/// Command-line usage is wrong (CLI exit code 2).
class UsageError : public Error {
public:
  using Error::Error;
};

/// A file is absent, unreadable or malformed (CLI exit code 1).
class FileError : public Error {
public:
  using Error::Error;
};

/// A numerical or domain failure, e.g. a rotation evaluated at a singularity (CLI exit code 1).
class DomainError : public Error {
public:
  using Error::Error;
};

} // namespace asvnav
