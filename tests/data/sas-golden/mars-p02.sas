begin_version
3
end_version
begin_metric
0
end_metric
22
begin_variable
var0
-1
5
Atom at(rover-a, w1)
Atom at(rover-a, w2)
Atom at(rover-a, w3)
Atom at(rover-a, w4)
Atom at(rover-a, w5)
end_variable
begin_variable
var1
-1
5
Atom at(rover-b, w1)
Atom at(rover-b, w2)
Atom at(rover-b, w3)
Atom at(rover-b, w4)
Atom at(rover-b, w5)
end_variable
begin_variable
var2
-1
3
Atom at-lander(lander-l, w1)
Atom at-lander(lander-l, w4)
Atom at-lander(lander-l, w5)
end_variable
begin_variable
var3
-1
2
Atom communicated-rock-data(w3)
NegatedAtom communicated-rock-data(w3)
end_variable
begin_variable
var4
-1
2
Atom communicated-soil-data(w4)
NegatedAtom communicated-soil-data(w4)
end_variable
begin_variable
var5
-1
2
Atom communicated-soil-data(w5)
NegatedAtom communicated-soil-data(w5)
end_variable
begin_variable
var6
-1
2
Atom empty(rover-a-store)
Atom full(rover-a-store)
end_variable
begin_variable
var7
-1
2
Atom empty(rover-b-store)
Atom full(rover-b-store)
end_variable
begin_variable
var8
-1
3
Atom have-rock-analysis(rover-a, w1)
Atom have-rock-analysis(rover-b, w1)
Atom rock-at(w1)
end_variable
begin_variable
var9
-1
3
Atom have-rock-analysis(rover-a, w3)
Atom have-rock-analysis(rover-b, w3)
Atom rock-at(w3)
end_variable
begin_variable
var10
-1
3
Atom have-soil-analysis(rover-a, w4)
Atom have-soil-analysis(rover-b, w4)
Atom soil-at(w4)
end_variable
begin_variable
var11
-1
3
Atom have-soil-analysis(rover-a, w5)
Atom have-soil-analysis(rover-b, w5)
Atom soil-at(w5)
end_variable
begin_variable
var12
-1
2
Atom path(w1, w2)
NegatedAtom path(w1, w2)
end_variable
begin_variable
var13
-1
2
Atom path(w1, w3)
NegatedAtom path(w1, w3)
end_variable
begin_variable
var14
-1
2
Atom path(w1, w4)
NegatedAtom path(w1, w4)
end_variable
begin_variable
var15
-1
2
Atom path(w2, w1)
NegatedAtom path(w2, w1)
end_variable
begin_variable
var16
-1
2
Atom path(w2, w5)
NegatedAtom path(w2, w5)
end_variable
begin_variable
var17
-1
2
Atom path(w3, w1)
NegatedAtom path(w3, w1)
end_variable
begin_variable
var18
-1
2
Atom path(w3, w4)
NegatedAtom path(w3, w4)
end_variable
begin_variable
var19
-1
2
Atom path(w4, w1)
NegatedAtom path(w4, w1)
end_variable
begin_variable
var20
-1
2
Atom path(w4, w3)
NegatedAtom path(w4, w3)
end_variable
begin_variable
var21
-1
2
Atom path(w5, w2)
NegatedAtom path(w5, w2)
end_variable
0
begin_state
0
3
1
1
1
1
0
0
2
2
2
2
0
0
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
3
3 0
4 0
5 0
end_goal
100
begin_operator
navigate rover-a w1 w2
1
12 0
1
0 0 0 1
1
end_operator
begin_operator
navigate rover-a w1 w3
1
13 0
1
0 0 0 2
1
end_operator
begin_operator
navigate rover-a w1 w4
1
14 0
1
0 0 0 3
1
end_operator
begin_operator
sample-rock rover-a rover-a-store w1
1
0 0
2
0 6 0 1
0 8 2 0
1
end_operator
begin_operator
navigate rover-b w4 w1
1
19 0
1
0 1 3 0
1
end_operator
begin_operator
navigate rover-b w4 w3
1
20 0
1
0 1 3 2
1
end_operator
begin_operator
sample-soil rover-b rover-b-store w4
1
1 3
2
0 7 0 1
0 10 2 1
1
end_operator
begin_operator
relocate lander-l w4 w1
0
1
0 2 1 0
1
end_operator
begin_operator
relocate lander-l w4 w5
0
1
0 2 1 2
1
end_operator
begin_operator
block-path dust-storm w1 w2
0
1
0 12 0 1
1
end_operator
begin_operator
block-path dust-storm w1 w3
0
1
0 13 0 1
1
end_operator
begin_operator
block-path dust-storm w1 w4
0
1
0 14 0 1
1
end_operator
begin_operator
block-path dust-storm w2 w1
0
1
0 15 0 1
1
end_operator
begin_operator
block-path dust-storm w2 w5
0
1
0 16 0 1
1
end_operator
begin_operator
block-path dust-storm w3 w1
0
1
0 17 0 1
1
end_operator
begin_operator
block-path dust-storm w3 w4
0
1
0 18 0 1
1
end_operator
begin_operator
block-path dust-storm w4 w1
0
1
0 19 0 1
1
end_operator
begin_operator
block-path dust-storm w4 w3
0
1
0 20 0 1
1
end_operator
begin_operator
block-path dust-storm w5 w2
0
1
0 21 0 1
1
end_operator
begin_operator
navigate rover-a w2 w1
1
15 0
1
0 0 1 0
1
end_operator
begin_operator
navigate rover-a w2 w5
1
16 0
1
0 0 1 4
1
end_operator
begin_operator
navigate rover-a w3 w1
1
17 0
1
0 0 2 0
1
end_operator
begin_operator
navigate rover-a w3 w4
1
18 0
1
0 0 2 3
1
end_operator
begin_operator
sample-rock rover-a rover-a-store w3
1
0 2
2
0 6 0 1
0 9 2 0
1
end_operator
begin_operator
navigate rover-a w4 w1
1
19 0
1
0 0 3 0
1
end_operator
begin_operator
navigate rover-a w4 w3
1
20 0
1
0 0 3 2
1
end_operator
begin_operator
sample-soil rover-a rover-a-store w4
1
0 3
2
0 6 0 1
0 10 2 0
1
end_operator
begin_operator
drop rover-a rover-a-store
0
1
0 6 1 0
1
end_operator
begin_operator
navigate rover-b w1 w2
1
12 0
1
0 1 0 1
1
end_operator
begin_operator
navigate rover-b w1 w3
1
13 0
1
0 1 0 2
1
end_operator
begin_operator
navigate rover-b w1 w4
1
14 0
1
0 1 0 3
1
end_operator
begin_operator
sample-rock rover-b rover-b-store w1
1
1 0
2
0 7 0 1
0 8 2 1
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w1 w4
3
1 0
2 1
10 1
1
0 4 -1 0
1
end_operator
begin_operator
navigate rover-b w3 w1
1
17 0
1
0 1 2 0
1
end_operator
begin_operator
navigate rover-b w3 w4
1
18 0
1
0 1 2 3
1
end_operator
begin_operator
sample-rock rover-b rover-b-store w3
1
1 2
2
0 7 0 1
0 9 2 1
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w3 w1
3
1 2
2 0
10 1
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w3 w4
3
1 2
2 1
10 1
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w3 w5
3
1 2
2 2
10 1
1
0 4 -1 0
1
end_operator
begin_operator
drop rover-b rover-b-store
0
1
0 7 1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w4 w5
3
1 3
2 2
10 1
1
0 4 -1 0
1
end_operator
begin_operator
relocate lander-l w1 w4
0
1
0 2 0 1
1
end_operator
begin_operator
relocate lander-l w1 w5
0
1
0 2 0 2
1
end_operator
begin_operator
relocate lander-l w5 w1
0
1
0 2 2 0
1
end_operator
begin_operator
relocate lander-l w5 w4
0
1
0 2 2 1
1
end_operator
begin_operator
navigate rover-a w5 w2
1
21 0
1
0 0 4 1
1
end_operator
begin_operator
sample-soil rover-a rover-a-store w5
1
0 4
2
0 6 0 1
0 11 2 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w5 w1
3
0 4
2 0
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w5 w4
3
0 4
2 1
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w5 w1
3
0 4
2 0
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w5 w4
3
0 4
2 1
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w1 w4
3
0 0
2 1
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w2 w1
3
0 1
2 0
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w2 w5
3
0 1
2 2
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w3 w1
3
0 2
2 0
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w3 w4
3
0 2
2 1
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w3 w5
3
0 2
2 2
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-a lander-l w3 w4 w5
3
0 3
2 2
9 0
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w1 w4
3
0 0
2 1
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w2 w1
3
0 1
2 0
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w2 w5
3
0 1
2 2
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w3 w1
3
0 2
2 0
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w3 w4
3
0 2
2 1
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w3 w5
3
0 2
2 2
10 0
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w4 w4 w5
3
0 3
2 2
10 0
1
0 4 -1 0
1
end_operator
begin_operator
navigate rover-b w2 w1
1
15 0
1
0 1 1 0
1
end_operator
begin_operator
navigate rover-b w2 w5
1
16 0
1
0 1 1 4
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w2 w1
3
1 1
2 0
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w2 w5
3
1 1
2 2
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w2 w1
3
1 1
2 0
10 1
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w2 w5
3
1 1
2 2
10 1
1
0 4 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w4 w5
3
1 3
2 2
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w1 w4
3
1 0
2 1
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w3 w1
3
1 2
2 0
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w3 w4
3
1 2
2 1
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w3 w5
3
1 2
2 2
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w1 w4
3
0 0
2 1
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w2 w1
3
0 1
2 0
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w2 w5
3
0 1
2 2
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w3 w1
3
0 2
2 0
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w3 w4
3
0 2
2 1
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w3 w5
3
0 2
2 2
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w4 w5
3
0 3
2 2
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w5 w1
3
0 4
2 0
11 0
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-a lander-l w5 w5 w4
3
0 4
2 1
11 0
1
0 5 -1 0
1
end_operator
begin_operator
navigate rover-b w5 w2
1
21 0
1
0 1 4 1
1
end_operator
begin_operator
sample-soil rover-b rover-b-store w5
1
1 4
2
0 7 0 1
0 11 2 1
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w5 w1
3
1 4
2 0
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-rock-data rover-b lander-l w3 w5 w4
3
1 4
2 1
9 1
1
0 3 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w5 w1
3
1 4
2 0
10 1
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w4 w5 w4
3
1 4
2 1
10 1
1
0 4 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w4 w5
3
1 3
2 2
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w1 w4
3
1 0
2 1
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w3 w1
3
1 2
2 0
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w3 w4
3
1 2
2 1
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w3 w5
3
1 2
2 2
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w2 w1
3
1 1
2 0
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w2 w5
3
1 1
2 2
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w5 w1
3
1 4
2 0
11 1
1
0 5 -1 0
1
end_operator
begin_operator
communicate-soil-data rover-b lander-l w5 w5 w4
3
1 4
2 1
11 1
1
0 5 -1 0
1
end_operator
0
