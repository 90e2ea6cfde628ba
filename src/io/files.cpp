#include "src/io/files.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>

namespace algvor {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& verb, int err) {
    throw FileError(path + ": cannot " + verb + ": " + std::strerror(err));
}

std::string directory_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos)
        return ".";
    if (slash == 0)
        return "/";
    return path.substr(0, slash);
}

std::string file_name_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Closes a descriptor and removes the temporary file unless released.
struct TempFile {
    std::string name;
    int fd = -1;
    bool keep = false;
    ~TempFile() {
        if (fd >= 0)
            ::close(fd);
        if (!keep && !name.empty())
            ::unlink(name.c_str());
    }
};

void write_all(int fd, const char* p, std::size_t left, const std::string& path) {
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            fail(path, "write", errno);
        }
        p += n;
        left -= std::size_t(n);
    }
}

} // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
    write_file_atomically(path,
                          [&](const FileSink& sink) { sink(content.data(), content.size()); });
}

/// Writes to what is not a regular file (a character device such as /dev/null or
/// /dev/stdout, a FIFO) in place: it cannot be replaced, and must not be (as root, a rename
/// over /dev/null would put a plain file there).
static void write_in_place(const std::string& path,
                           const std::function<void(const FileSink&)>& produce) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0)
        fail(path, "write", errno);
    struct Closer {
        int fd;
        ~Closer() {
            if (fd >= 0)
                ::close(fd);
        }
    } closer{fd};
    produce([&](const char* p, std::size_t left) { write_all(fd, p, left, path); });
    closer.fd = -1;
    if (::close(fd) != 0)
        fail(path, "write", errno);
}

/// The temporary file beside `path`, then rename(2).
static void write_replacing(const std::string& path,
                            const std::function<void(const FileSink&)>& produce) {
    const std::string name = file_name_of(path);
    if (name.empty() || name == "." || name == "..")
        fail(path, "write", EISDIR);

    // A name unique to this process and call: several threads may write at once.
    static std::atomic<unsigned long> counter{0};
    TempFile tmp;
    const std::string dir = directory_of(path);
    for (int attempt = 0;; ++attempt) {
        tmp.name = dir + "/." + name + ".tmp-" + std::to_string(::getpid()) + "-" +
                   std::to_string(counter.fetch_add(1));
        tmp.fd = ::open(tmp.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (tmp.fd >= 0)
            break;
        const int err = errno;
        if (err != EEXIST || attempt > 100) {
            tmp.name.clear(); // nothing was created
            fail(path, "write", err);
        }
    }

    produce([&](const char* p, std::size_t left) { write_all(tmp.fd, p, left, path); });
    if (::fsync(tmp.fd) != 0 && errno != EINVAL && errno != EROFS)
        fail(path, "write", errno);
    const int fd = tmp.fd;
    tmp.fd = -1;
    if (::close(fd) != 0)
        fail(path, "write", errno);

    // rename(2) replaces a file atomically; it refuses to replace a directory by a file.
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        fail(path, "write", EISDIR);
    if (::rename(tmp.name.c_str(), path.c_str()) != 0)
        fail(path, "write", errno);
    tmp.keep = true;
}

void write_file_atomically(const std::string& path,
                           const std::function<void(const FileSink&)>& produce) {
    if (path.empty())
        throw FileError("(empty file name): cannot write: empty path");
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0; // follows links
    const int stat_errno = errno;
    if (exists && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
        write_in_place(path, produce); // /dev/null, /dev/stdout, a FIFO
        return;
    }
    // A symbolic link stays a link: the file it names is replaced.
    struct stat lst {};
    if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
        if (!exists)
            fail(path, "write", stat_errno); // a dangling or looping link
        char* target = ::realpath(path.c_str(), nullptr);
        if (!target)
            fail(path, "write", errno);
        const std::string resolved = target;
        std::free(target);
        write_replacing(resolved, produce);
        return;
    }
    write_replacing(path, produce);
}

std::string read_file(const std::string& path) {
    // One read into a string of the file's size (a stringstream would copy a 10^6-cell
    // diagram's text several times over).
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        fail(path, "read", errno);
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0)
        fail(path, "read", errno);
    if (S_ISDIR(st.st_mode))
        fail(path, "read", EISDIR);
    std::string text;
    if (S_ISREG(st.st_mode))
        text.reserve(std::size_t(st.st_size));
    char buf[1 << 16];
    for (;;) {
        // read straight into the string when its room allows
        const std::size_t room = text.capacity() - text.size();
        if (room >= sizeof buf) {
            const std::size_t old = text.size();
            text.resize(text.capacity());
            const ssize_t n = ::read(fd, text.data() + old, room);
            if (n < 0) {
                text.resize(old);
                if (errno == EINTR)
                    continue;
                fail(path, "read", errno);
            }
            text.resize(old + std::size_t(n));
            if (n == 0)
                break;
            continue;
        }
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            fail(path, "read", errno);
        }
        if (n == 0)
            break;
        text.append(buf, std::size_t(n));
    }
    return text;
}

} // namespace algvor
