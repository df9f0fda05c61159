begin_version
3
end_version
begin_metric
0
end_metric
16
begin_variable
var0
-1
4
Atom at(rover-a, w1)
Atom at(rover-a, w2)
Atom at(rover-a, w3)
Atom at(rover-a, w4)
end_variable
begin_variable
var1
-1
3
Atom at-lander(lander-l, w1)
Atom at-lander(lander-l, w3)
Atom at-lander(lander-l, w4)
end_variable
begin_variable
var2
-1
2
Atom communicated-rock-data(w1)
NegatedAtom communicated-rock-data(w1)
end_variable
begin_variable
var3
-1
2
Atom communicated-soil-data(w4)
NegatedAtom communicated-soil-data(w4)
end_variable
begin_variable
var4
-1
2
Atom empty(rover-a-store)
Atom full(rover-a-store)
end_variable
begin_variable
var5
-1
2
Atom have-rock-analysis(rover-a, w1)
Atom rock-at(w1)
end_variable
begin_variable
var6
-1
2
Atom have-rock-analysis(rover-a, w3)
Atom rock-at(w3)
end_variable
begin_variable
var7
-1
2
Atom have-soil-analysis(rover-a, w4)
Atom soil-at(w4)
end_variable
begin_variable
var8
-1
2
Atom path(w1, w2)
NegatedAtom path(w1, w2)
end_variable
begin_variable
var9
-1
2
Atom path(w1, w3)
NegatedAtom path(w1, w3)
end_variable
begin_variable
var10
-1
2
Atom path(w1, w4)
NegatedAtom path(w1, w4)
end_variable
begin_variable
var11
-1
2
Atom path(w2, w1)
NegatedAtom path(w2, w1)
end_variable
begin_variable
var12
-1
2
Atom path(w3, w1)
NegatedAtom path(w3, w1)
end_variable
begin_variable
var13
-1
2
Atom path(w3, w4)
NegatedAtom path(w3, w4)
end_variable
begin_variable
var14
-1
2
Atom path(w4, w1)
NegatedAtom path(w4, w1)
end_variable
begin_variable
var15
-1
2
Atom path(w4, w3)
NegatedAtom path(w4, w3)
end_variable
0
begin_state
0
1
1
1
0
1
1
1
0
0
0
0
0
0
0
0
end_state
begin_goal
2
2 0
3 0
end_goal
44
begin_operator
navigate rover-a w1 w2
1
8 0
1
0 0 0 1
1
end_operator
begin_operator
navigate rover-a w1 w3
1
9 0
1
0 0 0 2
1
end_operator
begin_operator
navigate rover-a w1 w4
1
10 0
1
0 0 0 3
1
end_operator
begin_operator
sample-rock rover-a rover-a-store w1
1
0 0
2
0 4 0 1
0 5 1 0
1
end_operator
begin_operator
relocate lander-l w3 w1
0
1
0 1 1 0
1
end_operator
begin_operator
relocate lander-l w3 w4
0
1
0 1 1 2
1
end_operator
begin_operator
block-path dust-storm w1 w2
0
1
0 8 0 1
1
end_operator
begin_operator
block-path dust-storm w1 w3
0
1
0 9 0 1
1
end_operator
begin_operator
block-path dust-storm w1 w4
0
1
0 10 0 1
1
end_operator
begin_operator
block-path dust-storm w2 w1
0
1
0 11 0 1
1
end_operator
begin_operator
block-path dust-storm w3 w1
0
1
0 12 0 1
1
end_operator
begin_operator
block-path dust-storm w3 w4
0
1
0 13 0 1
1
end_operator
begin_operator
block-path dust-storm w4 w1
0
1
0 14 0 1
1
end_operator
begin_operator
block-path dust-storm w4 w3
0
1
0 15 0 1
1
end_operator
begin_operator
navigate rover-a w2 w1
1
11 0
1
0 0 1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w2 w1
3
0 1
1 0
5 0
1
0 2 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w2 w3
3
0 1
1 1
5 0
1
0 2 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w2 w4
3
0 1
1 2
5 0
1
0 2 -1 0
1
end_operator
begin_operator
navigate rover-a w3 w1
1
12 0
1
0 0 2 0
1
end_operator
begin_operator
navigate rover-a w3 w4
1
13 0
1
0 0 2 3
1
end_operator
begin_operator
sample-rock rover-a rover-a-store w3
1
0 2
2
0 4 0 1
0 6 1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w3 w1
3
0 2
1 0
5 0
1
0 2 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w3 w4
3
0 2
1 2
5 0
1
0 2 -1 0
1
end_operator
begin_operator
navigate rover-a w4 w1
1
14 0
1
0 0 3 0
1
end_operator
begin_operator
navigate rover-a w4 w3
1
15 0
1
0 0 3 2
1
end_operator
begin_operator
sample-soil rover-a rover-a-store w4
1
0 3
2
0 4 0 1
0 7 1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w4 w1
3
0 3
1 0
5 0
1
0 2 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w4 w3
3
0 3
1 1
5 0
1
0 2 -1 0
1
end_operator
begin_operator
drop rover-a rover-a-store
0
1
0 4 1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w1 w3
3
0 0
1 1
5 0
1
0 2 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w1 w1 w4
3
0 0
1 2
5 0
1
0 2 -1 0
1
end_operator
begin_operator
relocate lander-l w1 w3
0
1
0 1 0 1
1
end_operator
begin_operator
relocate lander-l w1 w4
0
1
0 1 0 2
1
end_operator
begin_operator
relocate lander-l w4 w1
0
1
0 1 2 0
1
end_operator
begin_operator
relocate lander-l w4 w3
0
1
0 1 2 1
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w1 w3
3
0 0
1 1
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w1 w4
3
0 0
1 2
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w2 w1
3
0 1
1 0
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w2 w3
3
0 1
1 1
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w2 w4
3
0 1
1 2
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w3 w1
3
0 2
1 0
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w3 w4
3
0 2
1 2
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w4 w1
3
0 3
1 0
7 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w4 w3
3
0 3
1 1
7 0
1
0 3 -1 0
1
end_operator
0
