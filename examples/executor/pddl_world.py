"""A small PDDL world of its own, for the reference executor (mars_executor.py).

It reads a domain and a problem (STRIPS with typing, negative and disjunctive conditions,
equality, quantifiers and conditional effects; costs are ignored) and keeps the state as a
set of ground atoms. run() executes one ground action the way a simulated robot would:
its precondition is checked in this world, deletes go before adds. Nothing here comes
from mars: an executor must not trust the planner's idea of the world.
"""

import re

ATOM_TOKEN = re.compile(r"\(|\)|[^\s()]+")


class PddlError(Exception):
    """A file this small reader cannot read, with where."""


def read_sexpr(text, name):
    """The text of a PDDL file as nested lists of lower-case words."""
    text = re.sub(r";[^\n]*", " ", text).lower()
    stack, top = [], []
    for token in ATOM_TOKEN.findall(text):
        if token == "(":
            stack.append(top)
            top = []
        elif token == ")":
            if not stack:
                raise PddlError(f"{name}: a ')' too many")
            done, top = top, stack.pop()
            top.append(done)
        else:
            top.append(token)
    if stack or len(top) != 1:
        raise PddlError(f"{name}: unbalanced parentheses")
    return top[0]


def typed_list(words):
    """'a b - t c' -> [(a, t), (b, t), (c, object)]."""
    out, pending, i = [], [], 0
    while i < len(words):
        if words[i] == "-":
            kind = words[i + 1]
            if isinstance(kind, list):  # (either a b): the first will do for typing
                kind = kind[1]
            out += [(w, kind) for w in pending]
            pending, i = [], i + 2
        else:
            pending.append(words[i])
            i += 1
    return out + [(w, "object") for w in pending]


def atom_text(atom):
    return "(" + " ".join(atom) + ")"


def parse_atom(text):
    """'(at rover-a w1)' -> ('at', 'rover-a', 'w1')."""
    words = ATOM_TOKEN.findall(text.lower())
    if len(words) < 3 or words[0] != "(" or words[-1] != ")" or "(" in words[1:-1] or ")" in words[1:-1]:
        raise PddlError(f"'{text}' is not one atom")
    return tuple(words[1:-1])


class Action:
    def __init__(self, expr):
        fields = dict(zip(expr[2::2], expr[3::2]))
        self.name = expr[1]
        self.parameters = [v for v, _ in typed_list(fields.get(":parameters", []))]
        self.precondition = fields.get(":precondition", ["and"])
        self.effect = fields.get(":effect", ["and"])


class World:
    def __init__(self, domain_text, problem_text, domain_name="domain", problem_name="problem"):
        domain = read_sexpr(domain_text, domain_name)
        problem = read_sexpr(problem_text, problem_name)
        self.parent = {}
        self.type_of = {}
        self.actions = {}
        self.predicates = {}
        for part in domain[2:]:
            head = part[0]
            if head == ":types":
                for child, parent in typed_list(part[1:]):
                    self.parent[child] = parent
            elif head == ":constants":
                self.type_of.update(typed_list(part[1:]))
            elif head == ":predicates":
                for p in part[1:]:
                    self.predicates[p[0]] = len(typed_list(p[1:]))
            elif head == ":action":
                action = Action(part)
                self.actions[action.name] = action
            elif head in (":derived", ":durative-action", ":functions"):
                if head != ":functions":
                    raise PddlError(f"{domain_name}: {head} is beyond this small world")
        self.state = set()
        self.goal = ["and"]
        for part in problem[2:]:
            head = part[0]
            if head == ":objects":
                self.type_of.update(typed_list(part[1:]))
            elif head == ":init":
                for atom in part[1:]:
                    if atom[0] not in ("=", "not"):  # numeric values, negated atoms: no atom
                        self.state.add(tuple(atom))
            elif head == ":goal":
                self.goal = part[1]
        # The predicates no action changes: a robot cannot change them either.
        changed = set()
        for action in self.actions.values():
            self._written(action.effect, changed)
        self.static = set(self.predicates) - changed

    def _written(self, effect, out):
        if not isinstance(effect, list) or not effect:
            return
        head = effect[0]
        if head == "and":
            for e in effect[1:]:
                self._written(e, out)
        elif head == "not":
            self._written(effect[1], out)
        elif head == "forall":
            self._written(effect[2], out)
        elif head == "when":
            self._written(effect[2], out)
        elif head not in ("increase", "decrease", "assign", "scale-up", "scale-down"):
            out.add(head)

    def is_a(self, obj, kind):
        t = self.type_of.get(obj)
        while t is not None:
            if t == kind:
                return True
            t = self.parent.get(t, "object" if t != "object" else None)
        return kind == "object"

    def objects(self, kind):
        return sorted(o for o in self.type_of if self.is_a(o, kind))

    def _bind(self, args, binding):
        return tuple(binding.get(a, a) for a in args)

    def _bindings(self, variables, binding):
        pairs = typed_list(variables)
        if not pairs:
            yield binding
            return
        (var, kind), rest = pairs[0], [w for p in pairs[1:] for w in (p[0], "-", p[1])]
        for obj in self.objects(kind):
            yield from self._bindings(rest, {**binding, var: obj})

    def holds(self, cond, binding, state=None):
        state = self.state if state is None else state
        if not cond:
            return True
        head = cond[0]
        if head == "and":
            return all(self.holds(c, binding, state) for c in cond[1:])
        if head == "or":
            return any(self.holds(c, binding, state) for c in cond[1:])
        if head == "not":
            return not self.holds(cond[1], binding, state)
        if head == "imply":
            return not self.holds(cond[1], binding, state) or self.holds(cond[2], binding, state)
        if head == "=":
            a, b = self._bind(cond[1:], binding)
            return a == b
        if head in ("exists", "forall"):
            test = any if head == "exists" else all
            return test(self.holds(cond[2], b, state) for b in self._bindings(cond[1], binding))
        return (head,) + self._bind(cond[1:], binding) in state

    def why_not(self, cond, binding):
        """The first literal of a false condition, for the answer's reason."""
        head = cond[0]
        if head == "and":
            for c in cond[1:]:
                if not self.holds(c, binding):
                    return self.why_not(c, binding)
        if head == "not" and cond[1][0] not in ("and", "or", "not", "exists", "forall", "imply", "="):
            return atom_text((cond[1][0],) + self._bind(cond[1][1:], binding)) + " is true"
        if head not in ("and", "or", "not", "exists", "forall", "imply", "="):
            return atom_text((head,) + self._bind(cond[1:], binding)) + " is false"
        return "its precondition does not hold"

    def _effects(self, effect, binding, adds, deletes):
        if not effect:
            return
        head = effect[0]
        if head == "and":
            for e in effect[1:]:
                self._effects(e, binding, adds, deletes)
        elif head == "not":
            deletes.add((effect[1][0],) + self._bind(effect[1][1:], binding))
        elif head == "forall":
            for b in self._bindings(effect[1], binding):
                self._effects(effect[2], b, adds, deletes)
        elif head == "when":
            if self.holds(effect[1], binding):
                self._effects(effect[2], binding, adds, deletes)
        elif head not in ("increase", "decrease", "assign", "scale-up", "scale-down"):
            adds.add((head,) + self._bind(effect[1:], binding))

    def run(self, action_text):
        """Runs one ground action here. Returns (changed atoms, None), or (None, why not)."""
        words = parse_atom(action_text)
        action = self.actions.get(words[0])
        if action is None:
            return None, f"the domain has no action {words[0]}"
        if len(words) - 1 != len(action.parameters):
            return None, f"{words[0]} takes {len(action.parameters)} arguments"
        binding = dict(zip(action.parameters, words[1:]))
        if not self.holds(action.precondition, binding):
            return None, self.why_not(action.precondition, binding)
        adds, deletes = set(), set()
        self._effects(action.effect, binding, adds, deletes)
        before = set(self.state)
        self.state = (self.state - deletes) | adds
        return before ^ self.state, None

    def set_atom(self, atom, value):
        if value:
            self.state.add(atom)
        else:
            self.state.discard(atom)

    def goal_holds(self):
        return self.holds(self.goal, {})
