# Regenerate with: python3 tests/data/bad/generate.py (rewrites every *.pddl here).
# Writes tests/data/bad/*.pddl. '@@' marks the offending token: the expected line:col is
# computed from where it stands (after the two header lines), then the marker is removed.
import os
OUT = os.path.dirname(os.path.abspath(__file__))
GOOD_D = '../good/domain.pddl'
GOOD_P = '../good/problem.pddl'

def dom(body, reqs=':strips :typing', name='d'):
    close = ")\n" if body.count('(') == body.count(')') else ""
    return f"(define (domain {name})\n  (:requirements {reqs})\n{body}{close}"

TYPES = "  (:types place thing - object)\n"
PREDS = "  (:predicates (at ?t - thing ?p - place) (free ?t - thing))\n"

cases = []
def case(name, kind, code, msg, text, binary=False):
    cases.append((name, kind, code, msg, text, binary))

# --- lexical ---
case('lex-nul-byte', 'domain', 31, 'not a text file', "(define (domain d)\n  (:requirements :strips)@@\x00\x01\x02)\n", True)
case('lex-control-byte', 'domain', 31, 'not a text file', "(define (domain d)\n  (:requirements :st@@\x07rips))\n", True)
case('lex-unterminated-list', 'domain', 31, 'unterminated list',
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p))\n  @@(:action a :parameters ()\n    :effect (p)\n")
case('lex-premature-eof', 'domain', 31, 'unterminated list',
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p) (q))\n  (:action a :parameters ()\n    :precondition (and (p) @@(q")
case('lex-stray-rparen', 'domain', 31, "unexpected ')'",
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p))\n  (:action a :parameters () :effect (p)))@@)\n")
case('syn-closed-too-early', 'domain', 31, "unexpected text after the end of the domain definition (one ')' too many",
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p)))\n  @@(:action a :parameters () :effect (p)))\n")
case('lex-nesting-1001', 'domain', 31, 'nested deeper than 1000',
     "(define (domain d) (:requirements :strips) (:predicates (p))\n (:action a :parameters () :precondition\n" + "(and " * 998 + "@@(and" + ")" * 999 + "\n :effect (p)))\n")
# --- syntax ---
case('syn-missing-define', 'domain', 31, "expected 'define'", "(@@domain d\n  (:requirements :strips))\n")
case('syn-swapped-files', 'domain', 31, 'swapped', "(define (@@problem p) (:domain d) (:init) (:goal (and)))\n")
case('syn-text-after-end', 'domain', 31, 'unexpected text after the end',
     dom(PREDS, ':strips :typing').replace("(define", "(define", 1) + "@@(:action a)\n")
case('syn-unknown-section', 'domain', 31, "unknown domain section ':predicate'",
     "(define (domain d)\n  (:requirements :strips)\n  (@@:predicate (p)))\n")
case('syn-unknown-action-key', 'domain', 31, "unknown key ':precondtion'",
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p))\n  (:action a :parameters ()\n    @@:precondtion (p) :effect (not (p))))\n")
case('syn-type-missing-after-dash', 'domain', 31, "expected a type after '-'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - @@)\n    :effect (free ?x)))\n"))
case('syn-parameter-not-variable', 'domain', 31, 'a ?variable',
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing @@y - place)\n    :effect (at ?x ?y)))\n"))
case('syn-not-two-arguments', 'domain', 31, "'not' takes exactly 1 condition",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :precondition (@@not (free ?x) (free ?x))\n    :effect (free ?x)))\n"))
case('syn-imply-one-argument', 'domain', 31, "'imply' takes exactly 2 conditions",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :precondition (@@imply (free ?x))\n    :effect (free ?x)))\n", ':strips :typing :disjunctive-preconditions'))
case('syn-condition-in-effect', 'domain', 31, "'or' is a condition, not an effect",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :effect (and (@@or (free ?x)))))\n"))
case('syn-effect-in-condition', 'domain', 31, "'when' is an effect, not a condition",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :precondition (@@when (free ?x) (free ?x))\n    :effect (free ?x)))\n"))
case('syn-not-of-compound-effect', 'domain', 31, "'not' in an effect takes an atom",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :effect (not (@@and (free ?x)))))\n"))
case('syn-unknown-requirement', 'domain', 31, "unknown requirement ':strips-plus'",
     "(define (domain d)\n  (:requirements :strips @@:strips-plus)\n  (:predicates (p)))\n")
case('syn-precondition-twice', 'domain', 31, "':precondition' given twice",
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p))\n  (:action a :parameters () :precondition (p)\n    @@:precondition (p) :effect (not (p))))\n")
case('syn-either-empty', 'domain', 31, "'(either)' names no type",
     dom(TYPES + "  (:predicates (at ?t - (either @@) ?p - place)))\n"))
case('syn-atom-list-argument', 'domain', 31, 'expected a term',
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :effect (free @@(?x))))\n"))
case('syn-problem-no-goal', 'problem', 31, "no '(:goal ...)' section",
     "@@(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1)))\n")
case('syn-problem-init-not-number', 'problem', 31, 'a number',
     "(define (problem p) (:domain rovers-lite)\n  (:init (= (total-cost) @@zero))\n  (:goal (and)))\n")
case('syn-metric-direction', 'problem', 31, "expected 'minimize' or 'maximize'",
     "(define (problem p) (:domain rovers-lite)\n  (:init)\n  (:goal (and))\n  (:metric @@minimise (total-cost)))\n")
# '(not ...)' in ':init' is read as Fast Downward reads it (ignored), but not against a true fact.
case('sem-init-true-and-false', 'problem', 31, "(free r1) is both true and false in ':init'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1) (not @@(free r1)))\n  (:goal (and)))\n")
case('syn-goal-twice', 'problem', 31, "section ':goal' given twice",
     "(define (problem p) (:domain rovers-lite)\n  (:init)\n  (:goal (and))\n  (@@:goal (and)))\n")
# --- unsupported (exit 34) ---
case('uns-derived-requirement', 'domain', 34, "requirement ':derived-predicates' is not supported",
     "(define (domain d)\n  (:requirements :strips @@:derived-predicates)\n  (:predicates (p)))\n")
case('uns-derived-section', 'domain', 34, 'derived predicates',
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p) (q))\n  (@@:derived (q) (p)))\n")
# ':numeric-fluents' is read while every function is static (as Fast Downward reads it); a
# numeric fluent that an action changes is refused where it is changed.
case('uns-numeric-fluent-changed', 'domain', 34, "effect 'decrease'",
     "(define (domain d)\n  (:requirements :strips :durative-actions :numeric-fluents)\n  (:predicates (p))\n  (:functions (fuel))\n  (:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (at start (p)) :effect (at end (@@decrease (fuel) 1))))\n")
case('uns-numeric-comparison', 'domain', 34, "comparison '>'",
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p))\n  (:functions (fuel))\n  (:action a :parameters () :precondition (@@> (fuel) 0) :effect (p)))\n")
case('uns-numeric-effect', 'domain', 34, "effect 'decrease'",
     "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p))\n  (:functions (fuel))\n  (:action a :parameters ()\n    :effect (and (p) (@@decrease (fuel) 1))))\n")
case('uns-increase-not-total-cost', 'domain', 34, "'increase' of 'fuel'",
     "(define (domain d)\n  (:requirements :strips :action-costs)\n  (:predicates (p))\n  (:functions (fuel) (total-cost))\n  (:action a :parameters ()\n    :effect (and (p) (increase @@(fuel) 1))))\n")
# PDDL 2.1 durative actions are read (tests/parser/durative_test.cpp); what mars does not
# model is refused at its place.
DUR = "(define (domain d)\n  (:requirements :strips :durative-actions)\n  (:predicates (p) (q))\n"
case('uns-duration-inequality', 'domain', 34, 'duration inequalities',
     DUR + "  (:durative-action a :parameters () :duration (@@<= ?duration 5)\n    :condition (at start (p)) :effect (at end (q))))\n")
case('uns-duration-at-start', 'domain', 34, "a duration constraint 'at start' or 'at end'",
     DUR + "  (:durative-action a :parameters () :duration (@@at start (= ?duration 5))\n    :condition (at start (p)) :effect (at end (q))))\n")
case('uns-continuous-effect', 'domain', 34, 'continuous effects',
     "(define (domain d)\n  (:requirements :strips :durative-actions :continuous-effects)\n  (:predicates (p))\n  (:functions (fuel))\n  (:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (at start (p))\n    :effect (and (at end (p)) (increase (fuel) (* @@#t 2)))))\n")
case('uns-when-across-times', 'domain', 34, 'a conditional effect whose condition and effect are not both at start or both at end',
     DUR + "  (:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (at start (p))\n    :effect (@@when (at start (p)) (at end (q)))))\n")
case('syn-durative-untimed-condition', 'domain', 31, "expected '(at start ...)', '(over all ...)' or '(at end ...)'",
     DUR + "  (:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (and (at start (p)) (@@q)) :effect (at end (q))))\n")
case('syn-durative-untimed-effect', 'domain', 31, "expected '(at start ...)' or '(at end ...)'",
     DUR + "  (:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (at start (p)) :effect (and (@@q))))\n")
case('syn-durative-over-all-effect', 'domain', 31, "'over all' is a condition, not an effect",
     DUR + "  (:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (at start (p)) :effect (@@over all (q))))\n")
case('syn-durative-no-duration', 'domain', 31, "durative action 'a' has no ':duration'",
     DUR + "  (:durative-action a :parameters ()\n    :condition (at start (p)) :effect (at end (q))@@))\n")
case('syn-durative-precondition', 'domain', 31, "a durative action has ':condition', not ':precondition'",
     DUR + "  (:durative-action a :parameters () :duration (= ?duration 1)\n    @@:precondition (p) :effect (at end (q))))\n")
case('syn-duration-variable', 'domain', 31, "expected '?duration' in '(= ?duration E)'",
     DUR + "  (:durative-action a :parameters (?x) :duration (= @@?x 1)\n    :condition (at start (p)) :effect (at end (q))))\n")
case('syn-duration-arity', 'domain', 31, "'/' takes two operands, found 3",
     "(define (domain d)\n  (:requirements :strips :durative-actions)\n  (:predicates (p))\n  (:functions (f))\n  (:durative-action a :parameters () :duration (= ?duration (@@/ (f) 2 3))\n    :condition (at start (p)) :effect (at end (p))))\n")
case('sem-duration-undefined-function', 'domain', 31, "undefined function 'speed'",
     "(define (domain d)\n  (:requirements :strips :typing :durative-actions)\n  (:types rover)\n  (:predicates (p))\n  (:durative-action a :parameters (?r - rover) :duration (= ?duration @@(speed ?r))\n    :condition (at start (p)) :effect (at end (p))))\n")
case('sem-duration-negative', 'domain', 31, 'negative duration -2',
     DUR + "  (:durative-action a :parameters () :duration (= ?duration @@-2)\n    :condition (at start (p)) :effect (at end (q))))\n")
case('sem-durative-unbound-variable', 'domain', 31, "unbound variable '?y'",
     "(define (domain d)\n  (:requirements :strips :durative-actions)\n  (:predicates (p ?x))\n  (:durative-action a :parameters (?x) :duration (= ?duration 1)\n    :condition (over all (p @@?y)) :effect (at end (p ?x))))\n")
case('sem-duplicate-durative-action', 'domain', 31, "duplicate action 'a'",
     DUR + "  (:action a :parameters () :effect (p))\n  (@@:durative-action a :parameters () :duration (= ?duration 1)\n    :condition (at start (p)) :effect (at end (q))))\n")
case('uns-object-fluent', 'domain', 34, 'object fluents',
     "(define (domain d)\n  (:requirements :strips :typing)\n  (:types place)\n  (:predicates (p))\n  (:functions (where) - @@place))\n")
case('uns-arithmetic-cost', 'domain', 34, "arithmetic '+'",
     "(define (domain d)\n  (:requirements :strips :action-costs)\n  (:predicates (p))\n  (:functions (total-cost) (c))\n  (:action a :parameters ()\n    :effect (and (p) (increase (total-cost) (@@+ (c) 1)))))\n")
case('uns-action-as-atom', 'domain', 34, "'go' is an action, not a predicate",
     dom(TYPES + PREDS + "  (:action go :parameters (?x - thing)\n    :precondition (forall (?y - thing) (not @@(go ?y)))\n    :effect (free ?x)))\n", ':strips :typing :universal-preconditions :negative-preconditions'))
# --- semantic: domain ---
case('sem-undefined-type-parameter', 'domain', 31, "undefined type 'vehicle'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing @@?v - vehicle)\n    :effect (free ?x)))\n"))
case('sem-undefined-type-constant', 'domain', 31, "undefined type 'city'",
     dom(TYPES + "  (:constants @@paris - city)\n" + PREDS))
case('sem-undefined-predicate-precondition', 'domain', 31, "undefined predicate 'at-robot'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing ?p - place)\n    :precondition (and (free ?x) @@(at-robot ?x ?p))\n    :effect (at ?x ?p)))\n"))
case('sem-undefined-predicate-effect', 'domain', 31, "undefined predicate 'busy'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :effect (and (free ?x) (not @@(busy ?x)))))\n"))
case('sem-undefined-constant', 'domain', 31, "undefined constant 'depot'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :effect (at ?x @@depot)))\n"))
case('sem-undefined-function', 'domain', 31, "undefined function 'distance'",
     dom(TYPES + PREDS + "  (:functions (total-cost))\n  (:action a :parameters (?x - thing ?p - place)\n    :effect (and (at ?x ?p) (increase (total-cost) @@(distance ?p ?p)))))\n", ':strips :typing :action-costs'))
case('sem-wrong-arity-predicate', 'domain', 31, "wrong number of arguments for predicate 'at': expected 2, found 1",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :precondition @@(at ?x)\n    :effect (free ?x)))\n"))
case('sem-wrong-arity-function', 'domain', 31, "wrong number of arguments for function 'cost': expected 1, found 0",
     dom(TYPES + PREDS + "  (:functions (total-cost) (cost ?x - thing))\n  (:action a :parameters (?x - thing)\n    :effect (and (free ?x) (increase (total-cost) @@(cost)))))\n", ':strips :typing :action-costs'))
case('sem-unbound-variable', 'domain', 31, "unbound variable '?p'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing)\n    :precondition (at ?x @@?p)\n    :effect (free ?x)))\n"))
case('sem-unbound-quantifier-variable', 'domain', 31, "unbound variable '?y'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing ?p - place)\n    :precondition (and (exists (?y - thing) (free ?y)) (at @@?y ?p))\n    :effect (free ?x)))\n", ':strips :typing :existential-preconditions'))
case('sem-wrong-type-variable', 'domain', 31, "argument 2 of predicate 'at' has the wrong type: '?y' is of type 'thing', expected 'place'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x ?y - thing)\n    :effect (at ?x @@?y)))\n"))
case('sem-wrong-type-constant', 'domain', 31, "argument 1 of predicate 'free' has the wrong type: 'base' is of type 'place'",
     dom(TYPES + "  (:constants base - place)\n" + PREDS + "  (:action a :parameters (?x - thing)\n    :effect (and (at ?x base) (free @@base))))\n"))
# A type declared twice is read as Fast Downward reads it: tests/parser/leniency_test.cpp.
case('sem-cyclic-types', 'domain', 31, 'cyclic type hierarchy',
     dom("  (:types @@place - thing\n          thing - place)\n" + PREDS))
case('sem-duplicate-constant', 'domain', 31, "duplicate constant 'base'",
     dom(TYPES + "  (:constants base - place box - thing @@base - place)\n" + PREDS))
case('sem-duplicate-predicate', 'domain', 31, "duplicate predicate 'free' with other parameters",
     dom(TYPES + "  (:predicates (at ?t - thing ?p - place) (free ?t - thing)\n               @@(free ?p - place)))\n"))
case('sem-duplicate-function', 'domain', 31, "duplicate function 'total-cost'",
     dom(TYPES + PREDS + "  (:functions (total-cost) @@(total-cost))\n", ':strips :typing :action-costs'))
case('sem-duplicate-action', 'domain', 31, "duplicate action 'a'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing) :effect (free ?x))\n  (@@:action a :parameters (?x - thing) :effect (not (free ?x))))\n"))
case('sem-duplicate-parameter', 'domain', 31, "duplicate parameter '?x' in action 'a'",
     dom(TYPES + PREDS + "  (:action a :parameters (?x - thing @@?x - place)\n    :effect (free ?x)))\n"))
case('sem-negative-cost', 'domain', 31, 'negative action cost',
     dom(TYPES + PREDS + "  (:functions (total-cost))\n  (:action a :parameters (?x - thing)\n    :effect (and (free ?x) (increase (total-cost) @@-1))))\n", ':strips :typing :action-costs'))
# --- semantic: problem ---
case('sem-undefined-type-object', 'problem', 31, "undefined type 'robot'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover @@r2 - robot)\n  (:init)\n  (:goal (and)))\n")
case('sem-undefined-object-init', 'problem', 31, "undefined object 'r9'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1) (free @@r9))\n  (:goal (and)))\n")
case('sem-undefined-object-goal', 'problem', 31, "undefined object 'w7'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover w1 - place)\n  (:init (at r1 w1))\n  (:goal (and (at r1 @@w7))))\n")
case('sem-undefined-predicate-init', 'problem', 31, "undefined predicate 'parked'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1)\n         @@(parked r1))\n  (:goal (and)))\n")
case('sem-undefined-predicate-goal', 'problem', 31, "undefined predicate 'done'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1))\n  (:goal (and (free r1) @@(done r1))))\n")
case('sem-undefined-function-init', 'problem', 31, "undefined function 'fuel'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (= (total-cost) 0) (= @@(fuel r1) 5))\n  (:goal (and)))\n")
case('sem-wrong-arity-init', 'problem', 31, "wrong number of arguments for predicate 'road': expected 2, found 3",
     "(define (problem p) (:domain rovers-lite)\n  (:objects w1 w2 - place)\n  (:init @@(road w1 w2 home))\n  (:goal (and)))\n")
case('sem-wrong-type-init', 'problem', 31, "argument 1 of predicate 'free' has the wrong type: 'w1' is of type 'place', expected 'rover'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover w1 - place)\n  (:init (free @@w1))\n  (:goal (and)))\n")
case('sem-duplicate-object', 'problem', 31, "duplicate object 'w1'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects w1 w2 - place\n            r1 - rover @@w1 - place)\n  (:init)\n  (:goal (and)))\n")
case('sem-equality-in-init', 'problem', 31, "'=' in ':init' is not allowed",
     "(define (problem p) (:domain rovers-lite)\n  (:objects w1 w2 - place)\n  (:init (road w1 w2) @@(= w1 w2))\n  (:goal (and)))\n")
case('sem-variable-in-init', 'problem', 31, "variable '?w' in ':init'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects w1 w2 - place)\n  (:init (road w1 @@?w))\n  (:goal (and)))\n")
case('sem-unbound-variable-goal', 'problem', 31, "unbound variable '?r'",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1))\n  (:goal (free @@?r)))\n")
case('uns-timed-initial-literal', 'problem', 34, "timed initial literals '(at TIME (...))' are not supported",
     "(define (problem p) (:domain rovers-lite)\n  (:objects r1 - rover)\n  (:init (free r1) @@(at 10 (free r1)))\n  (:goal (and)))\n")
case('sem-function-value-twice', 'problem', 31, "function value '(total-cost)' given twice",
     "(define (problem p) (:domain rovers-lite)\n  (:init (= (total-cost) 0)\n         @@(= (total-cost) 1))\n  (:goal (and)))\n")

os.makedirs(OUT, exist_ok=True)
for f in os.listdir(OUT):
    if f.endswith('.pddl') or f.endswith('.expect'): os.remove(os.path.join(OUT, f))
for name, kind, code, msg, text, binary in cases:
    partner = ('; problem ' + GOOD_P) if kind == 'domain' else ('; domain ' + GOOD_D)
    i = text.index('@@')
    before = text[:i]
    line = before.count('\n') + 3  # two header lines
    col = i - (before.rfind('\n') + 1) + 1
    body = text.replace('@@', '', 1)
    header = f"; expect {code} {line}:{col} {msg}\n{partner}\n"
    with open(os.path.join(OUT, name + '.pddl'), 'wb') as fh:
        fh.write((header + body).encode('latin-1'))
# Files that cannot carry a comment: the expectation sits beside them.
open(os.path.join(OUT, 'lex-empty.pddl'), 'w').close()
with open(os.path.join(OUT, 'lex-empty.pddl.expect'), 'w') as fh:
    fh.write(f"; expect 31 1:1 empty file\n; problem {GOOD_P}\n")
with open(os.path.join(OUT, 'lex-binary-start.pddl'), 'wb') as fh:
    fh.write(bytes([0x7f, 0x45, 0x4c, 0x46, 2, 1, 1, 0, 0, 0]) + b'(define')
with open(os.path.join(OUT, 'lex-binary-start.pddl.expect'), 'w') as fh:
    fh.write(f"; expect 31 1:8 not a text file\n; problem {GOOD_P}\n")
with open(os.path.join(OUT, 'lex-only-comments.pddl'), 'w') as fh:
    fh.write("; nothing but comments here\n;; (define (domain d)) is commented out\n")
with open(os.path.join(OUT, 'lex-only-comments.pddl.expect'), 'w') as fh:
    fh.write(f"; expect 31 1:1 no PDDL in the file\n; problem {GOOD_P}\n")
print(len(cases) + 3, 'files')
