; A ferry domain written with the constructs outside PDDL that Fast Downward's translator
; reads anyway (tests/parser/leniency_test.cpp, tests/cli/check_test.cpp): a name directly
; followed by '?', a type declared twice (car has both parents), '- type' with no name
; before it, a predicate declared twice the same way, and the requirement ':negation'.
(define (domain ferry-lenient)
  (:requirements :typing :negation)
  (:types place movable vehicle - object
          car - movable
          car - vehicle)
  (:predicates (at?x - movable ?p - place)
               (on ?v - vehicle)
               (ferry-at ?p - place)
               (free)
               (free))
  (:action sail
    :parameters (?from ?to - place)
    :precondition (and (ferry-at?from) (not (ferry-at ?to)))
    :effect (and (ferry-at ?to) (not (ferry-at ?from))))
  (:action board
    :parameters (?c - car ?p - place)
    :precondition (and (at?c?p) (ferry-at ?p) (free))
    :effect (and (on ?c) (not (at ?c ?p)) (not (free))))
  (:action debark
    :parameters (?c - car ?p - place)
    :precondition (and (on ?c) (ferry-at ?p))
    :effect (and (at ?c ?p) (free) (not (on ?c)))))
