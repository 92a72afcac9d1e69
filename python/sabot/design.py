"""design.py: a petal design (sb_design, include/sabot/design.h): loaded from a design file or
built from the defaults, read and changed key by key by the dotted names of the file
("geometry.scoop.position_mm", in the file's units), checked as the files are, and written.

Depends on _lib.py (the kernel's sb_design_* functions) and errors.py. Every check and message
is the library's: a value a design file could not hold is refused with the text the command
line prints for it.
"""

import ctypes
import numbers
import os
import re
import tempfile

from . import _lib
from ._lib import F, check, dec, enc, errbuf
from .errors import InputError


def _number_keys():
    return frozenset(_lib.strings(F.sb_design_number_keys()))


NUMBER_KEYS = _number_keys()
KEYS = tuple(_lib.strings(F.sb_design_keys()))
_TEXT_MAX = 2 * _lib._layout.SB_NAME_MAX + 64


class Design:
    """A design: the keys of a design file by their dotted names.

    d = Design.load("designs/lift-hole.yaml")
    d["geometry.scoop.position_mm"] = 10      # checked at once, as a file's value is
    d.update({"geometry.scoop.position_mm": 12.2, "geometry.cavity.start_mm": 22.4})

    Each change leaves a valid design or raises InputError and changes nothing: the key must
    exist, the value must read as the file's would, and the design must then pass the file's
    checks (the key's range, the relations between keys); update() sets several keys and
    checks once, for changes that are valid only together.
    """

    __slots__ = ("_d",)

    def __init__(self):
        """The defaults of every key and the reference conventional petal (name "default")."""
        self._d = _lib.Design()
        F.sb_design_defaults(ctypes.byref(self._d))

    # ---- making one ----

    @classmethod
    def load(cls, path):
        """Reads and checks a design file; InputError with "FILE:LINE:COL: error: ..."."""
        d = cls.__new__(cls)
        d._d = _lib.Design()
        err = errbuf()
        check(F.sb_design_load(enc(os.fspath(path)), ctypes.byref(d._d), err, len(err)), err)
        return d

    @classmethod
    def from_text(cls, text, name="<string>"):
        """Reads a design file's text; name stands for the file in messages."""
        d = cls.__new__(cls)
        d._d = _lib.Design()
        err = errbuf()
        check(F.sb_design_load_string(enc(text), enc(name), ctypes.byref(d._d), err, len(err)),
              err)
        return d

    def copy(self):
        d = Design.__new__(Design)
        d._d = _lib.Design()
        ctypes.pointer(d._d)[0] = self._d
        return d

    __copy__ = copy

    def __deepcopy__(self, memo):
        return self.copy()

    # ---- reading ----

    @property
    def name(self):
        return dec(self._d.name)

    @property
    def source(self):
        """The file it was loaded from ("" when built here)."""
        return dec(self._d.source)

    def keys(self):
        """Every key of a design file, in the file's order."""
        return list(KEYS)

    def __contains__(self, key):
        return key in KEYS

    def __iter__(self):
        return iter(KEYS)

    def __getitem__(self, key):
        """A number (float, file units), "auto", True/False, an enum word or the name."""
        buf = ctypes.create_string_buffer(_TEXT_MAX)
        if F.sb_design_get_text(ctypes.byref(self._d), enc(key), buf, len(buf)) != 0:
            raise KeyError(key)
        text = dec(buf.value)
        if key in NUMBER_KEYS and text != "auto":
            v = ctypes.c_double()
            F.sb_design_get_number(ctypes.byref(self._d), enc(key), ctypes.byref(v))
            return v.value
        if key != "name" and text in ("true", "false"):
            return text == "true"
        return text

    def get(self, key, default=None):
        return self[key] if key in KEYS else default

    def to_dict(self):
        return {k: self[k] for k in KEYS}

    # ---- changing ----

    def __setitem__(self, key, value):
        self.update({key: value})

    def update(self, values=(), **kw):
        """Sets every key of values (a mapping or pairs), then checks the design once; on any
        error raises InputError and the design is left as it was."""
        items = list(dict(values).items()) + list(kw.items())
        new = self.copy()
        for key, value in items:
            new._set(key, value)
        new.validate()
        ctypes.pointer(self._d)[0] = new._d

    def _set(self, key, value):
        err = errbuf()
        p = ctypes.byref(self._d)
        if key not in KEYS:
            raise InputError(self._context() + _unknown_key(self, key), -1)
        if isinstance(value, bool):
            st = F.sb_design_set_text(p, enc(key), b"true" if value else b"false", err, len(err))
        elif isinstance(value, numbers.Real) and key in NUMBER_KEYS:
            st = F.sb_design_set_number(p, enc(key), float(value), err, len(err))
        else:
            st = F.sb_design_set_text(p, enc(key), enc(str(value)), err, len(err))
        if st < 0:
            raise InputError(self._context() + dec(err.value), st)

    def _context(self):
        """The head of a message about this design: the one sb_design_validate writes."""
        if self.source:
            return "%s: error: " % self.source
        return "design '%s': error: " % self.name

    # ---- checking and writing ----

    def validate(self):
        """The file's checks (every key in its range, the geometric margins, the relations
        between keys), as every run makes them; InputError with the first failure."""
        err = errbuf()
        check(F.sb_design_validate(ctypes.byref(self._d), err, len(err)), err)

    def write(self, path):
        """Writes a design file that load() reads back to the same values, bit for bit."""
        err = errbuf()
        f = _lib.LIBC.fopen(enc(os.fspath(path)), b"w")
        if not f:
            raise OSError(ctypes.get_errno(), "cannot open %s" % os.fspath(path))
        st = F.sb_design_write(ctypes.byref(self._d), f, err, len(err))
        if _lib.LIBC.fclose(f) != 0 and st == 0:
            raise OSError("cannot write %s" % os.fspath(path))
        check(st, err)

    def text(self):
        """The design file's text write() writes."""
        fd, path = tempfile.mkstemp(suffix=".yaml")
        os.close(fd)
        try:
            self.write(path)
            with open(path, encoding="utf-8") as f:
                return f.read()
        finally:
            os.unlink(path)

    def __eq__(self, other):
        return isinstance(other, Design) and self.to_dict() == other.to_dict()

    def __repr__(self):
        where = " from %s" % self.source if self.source else ""
        return "<sabot.Design %r%s>" % (self.name, where)

    # the struct, for the other modules
    @property
    def _ref(self):
        return ctypes.byref(self._d)


def _unknown_key(design, key):
    """What a design file hears about key: the design's own file (its write()) with key put
    where a file would nest it is given to the library's reader, and the reader's message
    about the key is kept, without the file's line and column. The library's words, so the
    message is the one `sabot run` prints for the same key in a file."""
    inside = [k for k in KEYS if k.startswith(key + ".")]
    if inside:
        return "%s: a section of a design file, not a key (allowed: its keys, e.g. %s)" % (
            key, inside[0])
    parts = key.split(".")
    lines = design.text().splitlines()
    at, end, depth = len(lines), len(lines), 0
    start = 0
    for i, part in enumerate(parts[:-1]):
        head = re.compile("^" + "  " * i + re.escape(part) + r":(\s|$)")
        found = next((j for j in range(start, end) if head.match(lines[j])), None)
        if found is None:
            break
        depth, start = i + 1, found + 1
        inner = "  " * (i + 1)
        end = next((j for j in range(start, end)
                    if lines[j].strip() and not lines[j].startswith(inner)), end)
        at = start
    lines[at:at] = ["  " * k + parts[k] + ":" for k in range(depth, len(parts) - 1)] + [
        "  " * (len(parts) - 1) + parts[-1] + ": 0"]
    err = errbuf()
    scratch = _lib.Design()
    F.sb_design_load_string(enc("\n".join(lines) + "\n"), b"key", ctypes.byref(scratch), err,
                            len(err))
    m = re.match(r"key:\d+:\d+: error: (.*)", dec(err.value))
    if m and m.group(1).startswith(key + ":"):
        return m.group(1)
    return "%s: unknown design key (allowed: the keys of a design file, e.g. run.mode)" % key


def as_design(d):
    """A Design, or a path loaded as one."""
    if isinstance(d, Design):
        return d
    if isinstance(d, (str, bytes, os.PathLike)):
        return Design.load(d)
    raise TypeError("a sabot.Design or a design file's path expected, got %r" % type(d))
