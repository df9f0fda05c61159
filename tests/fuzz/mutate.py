"""Mutations of the inputs mars reads, for the whole-command harness (tests/fuzz/commands.py).

Each mutator takes the input's bytes and a random.Random and returns new bytes. Which ones
apply depends on the kind of input: PDDL and output.sas are text with names in them, JSON
files (plan.json, ts.json, states, scenarios, messages) are mutated as trees as well as
bytes, and the binary T' (ts.mars) as fixed-width integers. Every mutation is drawn from the
one generator it is given, so a case replays from its seed.
"""
import json
import re

# Bytes that are not UTF-8 on their own: a continuation byte, a lead byte without its
# continuation, an overlong form, a surrogate's encoding, bytes UTF-8 never uses.
NOT_UTF8 = [b"\x80", b"\xbf", b"\xc3", b"\xe2\x82", b"\xc0\xaf", b"\xed\xa0\x80", b"\xff", b"\xfe",
            b"\xf8\x88\x80\x80\x80", b"\xf4\x90\x80\x80"]
# Valid UTF-8 that is not ASCII: names may hold it, and every writer must keep it whole.
UTF8 = ["é", "ü", "ß", "日本", "\u00a0", "\u200b", "\U0001f680", "\ufeff", "\u2028"]
PDDL_TOKENS = [b"(", b")", b"-", b"?x", b"?", b"and", b"or", b"not", b"=", b"either", b"object",
               b":action", b":parameters", b":precondition", b":effect", b":types", b":objects",
               b":init", b":goal", b":constants", b":predicates", b":requirements", b"forall",
               b"exists", b"when", b"imply", b"increase", b"(total-cost)", b":functions",
               b":metric", b"minimize", b"0", b"-1", b"99999999999999999999", b"1.5", b"all",
               b"control", b"#", b"+", b"/", b";", b"\n", b"\t", b"\r", b"\x00", b"\x01", b"\x7f",
               # PDDL 2.1
               b":durative-action", b":duration", b":condition", b"?duration", b"at start",
               b"at end", b"over all", b"(at start", b"(over all", b"(total-time)", b"#t", b"*",
               b"<=", b":durative-actions", b":numeric-fluents", b"(at 10", b"[5.000]", b"0.001:"]
SAS_TOKENS = [b"0", b"1", b"-1", b"-2", b"2147483648", b"99999999999999999999", b"", b" ",
              b"begin_variable", b"end_variable", b"begin_operator", b"end_operator",
              b"begin_state", b"end_state", b"begin_goal", b"end_goal", b"Atom a()",
              b"NegatedAtom a()", b"<none of those>", b"\r"]
JSON_VALUES = [None, True, False, 0, -1, 1, 2**31, 2**63, -(2**63), 2**64, 1e308, -1e-308, 0.5,
               "", " ", "()", "(", "(at)", "(at rover-a w2)", "(at rover-a w2", "x" * 300, "all",
               "control", "mars/t/#", "a/b", "+", "\u0000", "\ud7ff", "\udc80", "x\ud800y", [], {}, [[]], [{}],
               {"": None}, [None], ["(at rover-a w2)"] * 3]
INT_EXTREMES = [0, 1, 0xFF, 0xFFFF, 0x7FFFFFFF, 0x80000000, 0xFFFFFFFF]


def _pick_span(data, rng, max_len=64):
    if not data:
        return 0, 0
    start = rng.randrange(len(data))
    return start, min(len(data), start + rng.randrange(1, max_len + 1))


def flip_byte(data, rng):
    if not data:
        return data
    i = rng.randrange(len(data))
    return data[:i] + bytes([data[i] ^ (1 << rng.randrange(8))]) + data[i + 1:]


def random_byte(data, rng):
    if not data:
        return bytes([rng.randrange(256)])
    i = rng.randrange(len(data))
    return data[:i] + bytes([rng.randrange(256)]) + data[i + 1:]


def delete_span(data, rng):
    a, b = _pick_span(data, rng)
    return data[:a] + data[b:]


def duplicate_span(data, rng):
    a, b = _pick_span(data, rng)
    at = rng.randrange(len(data) + 1)
    return data[:at] + data[a:b] + data[at:]


def truncate(data, rng):
    return data[:rng.randrange(len(data) + 1)] if data else data


def swap_lines(data, rng):
    lines = data.split(b"\n")
    if len(lines) < 2:
        return data
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    lines[i], lines[j] = lines[j], lines[i]
    return b"\n".join(lines)


def _insert(data, rng, piece):
    at = rng.randrange(len(data) + 1)
    return data[:at] + piece + data[at:]


def _names(data):
    return [m.span() for m in re.finditer(rb"[A-Za-z][A-Za-z0-9_-]*", data)]


def name_not_utf8(data, rng):
    """A byte that is not UTF-8 inside a name: the class of issue 24's exit 32."""
    spans = _names(data)
    piece = rng.choice(NOT_UTF8)
    if not spans:
        return _insert(data, rng, piece)
    a, b = rng.choice(spans)
    at = rng.randrange(a, b + 1)
    return data[:at] + piece + data[at:]


def name_utf8(data, rng):
    """Valid UTF-8 beyond ASCII inside a name (or replacing one everywhere it occurs)."""
    spans = _names(data)
    piece = rng.choice(UTF8).encode()
    if not spans:
        return _insert(data, rng, piece)
    a, b = rng.choice(spans)
    if rng.random() < 0.5:
        return data.replace(data[a:b], data[a:b] + piece)
    return data[:b] + piece + data[b:]


def rename_everywhere(data, rng):
    """One name replaced by another name of the file everywhere: a consistent but wrong file."""
    names = sorted({data[a:b] for a, b in _names(data)})
    if len(names) < 2:
        return data
    x, y = rng.sample(names, 2)
    return re.sub(rb"\b" + re.escape(x) + rb"\b", y, data)


def _lists(data):
    """The spans of balanced '(...)' lists (comments are not told apart: a mutant anyway)."""
    spans, stack = [], []
    for i, c in enumerate(data):
        if c == 0x28:
            stack.append(i)
        elif c == 0x29 and stack:
            spans.append((stack.pop(), i + 1))
    return spans


def list_delete(data, rng):
    spans = _lists(data)
    if not spans:
        return data
    a, b = rng.choice(spans)
    return data[:a] + data[b:]


def list_duplicate(data, rng):
    spans = _lists(data)
    if not spans:
        return data
    a, b = rng.choice(spans)
    return data[:b] + b" " + data[a:b] + data[b:]


def list_swap(data, rng):
    """Two lists that do not overlap trade places (an effect for a precondition, ...)."""
    spans = _lists(data)
    for _ in range(8):
        (a, b), (c, d) = sorted(rng.sample(spans, 2)) if len(spans) > 1 else ((0, 0), (0, 0))
        if b <= c:
            return data[:a] + data[c:d] + data[b:c] + data[a:b] + data[d:]
    return data


def name_swap_one(data, rng):
    """One occurrence of a name replaced by another name of the file."""
    spans = _names(data)
    if len(spans) < 2:
        return data
    a, b = rng.choice(spans)
    c, d = rng.choice(spans)
    return data[:a] + data[c:d] + data[b:]


def token(tokens):
    def insert_token(data, rng):
        return _insert(data, rng, b" " + rng.choice(tokens) + b" ")
    insert_token.__name__ = "insert_token"
    return insert_token


def number(data, rng):
    """A number in the text replaced by another (the counts and indices of output.sas)."""
    spans = [m.span() for m in re.finditer(rb"-?\d+", data)]
    if not spans:
        return data
    a, b = rng.choice(spans)
    value = rng.choice([b"0", b"1", b"-1", b"2", b"3", b"100", b"65535", b"2147483647",
                        b"2147483648", b"-2147483649", b"99999999999999999999"])
    return data[:a] + value + data[b:]


TEXT_MUTATORS = [flip_byte, random_byte, delete_span, duplicate_span, truncate, swap_lines,
                 name_not_utf8, name_utf8, rename_everywhere]
# Most mutants should still parse, so that what comes after reading is reached.
STRUCTURE_MUTATORS = [list_delete, list_duplicate, list_swap, name_swap_one, rename_everywhere]
PDDL_MUTATORS = TEXT_MUTATORS + [token(PDDL_TOKENS)] * 2 + [name_not_utf8] + STRUCTURE_MUTATORS * 3
SAS_MUTATORS = TEXT_MUTATORS + [token(SAS_TOKENS), number, number, number]


# --- JSON trees ---

def _paths(node, path=()):
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, path + (i,))


def _get(node, path):
    for p in path:
        node = node[p]
    return node


def _set(root, path, value):
    if not path:
        return value
    _get(root, path[:-1])[path[-1]] = value
    return root


def _mutate_string(s, rng):
    raw = s.encode("utf-8", "surrogatepass")
    choice = rng.randrange(6)
    if choice == 0:
        return s + rng.choice(UTF8)
    if choice == 1:
        return rng.choice(PDDL_TOKENS).decode("latin-1") + s
    if choice == 2:
        return s[: rng.randrange(len(s) + 1)]
    if choice == 3:  # a byte that is not UTF-8, escaped by the writer as \u00XX: valid JSON
        return raw.decode("latin-1", "replace")[:] + rng.choice(NOT_UTF8).decode("latin-1")
    if choice == 4:
        return s.upper()
    return s.replace(" ", rng.choice(["", "  ", "\t", "\n", " ( "]), 1)


def json_tree(data, rng):
    """A node of the document changed: another type, a key gone, an element repeated, a
    string altered. Invalid JSON is left to the byte mutators."""
    try:
        root = json.loads(data)
    except (ValueError, UnicodeDecodeError):
        return flip_byte(data, rng)
    for _ in range(rng.randrange(1, 4)):
        paths = list(_paths(root))
        path = rng.choice(paths)
        node = _get(root, path)
        action = rng.choice([0, 1, 2, 3, 4, 5, 5, 5, 1, 4])
        if action == 0 or (action == 5 and not path):
            root = _set(root, path, json.loads(json.dumps(rng.choice(JSON_VALUES))))
        elif action == 1 and isinstance(node, str):
            root = _set(root, path, _mutate_string(node, rng))
        elif action == 2 and isinstance(node, dict) and node:
            del node[rng.choice(list(node))]
        elif action == 3 and isinstance(node, list) and node:
            i = rng.randrange(len(node))
            node.insert(rng.randrange(len(node) + 1), json.loads(json.dumps(node[i])))
        elif action == 4 and isinstance(node, list) and len(node) > 1:
            rng.shuffle(node)
        elif action == 5 and path and isinstance(node, str) and rng.random() < 0.5:
            strings = [s for s in (_get(root, p) for p in paths) if isinstance(s, str)]
            root = _set(root, path, rng.choice(strings))
        elif action == 5 and path:  # another node of the same document in its place
            other = _get(root, rng.choice(paths))
            root = _set(root, path, json.loads(json.dumps(other)))
        elif isinstance(node, (int, float)) and not isinstance(node, bool):
            root = _set(root, path, rng.choice([0, -1, 1, node + 1, node - 1, -node, 2**31, 2**53 + 1,
                                                10**30, 0.5, float(node)]))
        elif isinstance(node, str):
            root = _set(root, path, _mutate_string(node, rng))
    return json.dumps(root, ensure_ascii=rng.random() < 0.5).encode("utf-8", "surrogatepass")


JSON_MUTATORS = [json_tree] * 8 + [flip_byte, delete_span, truncate, name_not_utf8, name_utf8,
                                   duplicate_span]


# --- the binary T' ---

def overwrite_int(data, rng):
    if len(data) < 4:
        return data
    i = rng.randrange(0, len(data) - 3) & ~3
    value = rng.choice(INT_EXTREMES + [int.from_bytes(data[i:i + 4], "little") + rng.choice([-1, 1])])
    return data[:i] + (value & 0xFFFFFFFF).to_bytes(4, "little") + data[i + 4:]


def header_int(data, rng):
    """An integer of the first 256 bytes (the header, the section table) changed."""
    if len(data) < 8:
        return data
    i = rng.randrange(0, min(len(data), 256) - 3) & ~3
    value = rng.choice(INT_EXTREMES + [int.from_bytes(data[i:i + 4], "little") + rng.choice([-1, 1, 8])])
    return data[:i] + (value & 0xFFFFFFFF).to_bytes(4, "little") + data[i + 4:]


BINARY_MUTATORS = [flip_byte, random_byte, truncate, overwrite_int, header_int, header_int,
                   name_not_utf8, delete_span, duplicate_span]

MUTATORS = {"pddl": PDDL_MUTATORS, "sas": SAS_MUTATORS, "json": JSON_MUTATORS, "ipc": PDDL_MUTATORS,
            "binary": BINARY_MUTATORS, "lines": JSON_MUTATORS}


def mutate(kind, data, rng):
    """One to three mutations of an input of `kind`; returns the bytes and what was done."""
    done = []
    if kind == "lines":  # JSON lines (a --stream input): mutate one line
        lines = data.split(b"\n")
        i = rng.randrange(len(lines))
        m = rng.choice(JSON_MUTATORS)
        lines[i] = m(lines[i], rng)
        return b"\n".join(lines), [f"{m.__name__}@line{i + 1}"]
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        m = rng.choice(MUTATORS[kind])
        data = m(data, rng)
        done.append(m.__name__)
    return data, done
