begin_version
3
end_version
begin_metric
0
end_metric
4
begin_variable
var0
-1
3
Atom at(c1, a)
Atom at(c1, b)
<none of those>
end_variable
begin_variable
var1
-1
3
Atom at(c2, a)
Atom at(c2, b)
<none of those>
end_variable
begin_variable
var2
-1
2
Atom ferry-at(a)
Atom ferry-at(b)
end_variable
begin_variable
var3
-1
3
Atom free()
Atom on(c1)
Atom on(c2)
end_variable
2
begin_mutex_group
3
0 0
0 1
3 1
end_mutex_group
begin_mutex_group
3
1 0
1 1
3 2
end_mutex_group
begin_state
0
0
0
0
end_state
begin_goal
2
0 1
1 1
end_goal
10
begin_operator
sail a b
0
1
0 2 0 1
1
end_operator
begin_operator
board c1 a
1
2 0
2
0 0 0 2
0 3 0 1
1
end_operator
begin_operator
board c2 a
1
2 0
2
0 1 0 2
0 3 0 2
1
end_operator
begin_operator
sail b a
0
1
0 2 1 0
1
end_operator
begin_operator
debark c1 b
1
2 1
2
0 0 -1 1
0 3 1 0
1
end_operator
begin_operator
debark c2 b
1
2 1
2
0 1 -1 1
0 3 2 0
1
end_operator
begin_operator
debark c1 a
1
2 0
2
0 0 -1 0
0 3 1 0
1
end_operator
begin_operator
debark c2 a
1
2 0
2
0 1 -1 0
0 3 2 0
1
end_operator
begin_operator
board c1 b
1
2 1
2
0 0 1 2
0 3 0 1
1
end_operator
begin_operator
board c2 b
1
2 1
2
0 1 1 2
0 3 0 2
1
end_operator
0
