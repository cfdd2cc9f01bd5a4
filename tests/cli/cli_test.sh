#!/bin/sh
# cli_test.sh -- end-to-end tests of `optri triangulate`, one case per call:
#
#   sh cli_test.sh CASE OPTRI HOUSE_DIR WORK_DIR SOURCE_DIR [DEMO]
#
# CASE is a function name below without its t_ prefix; CTest registers each
# as cli.CASE (tests/cli/CMakeLists.txt).  WORK_DIR is emptied first.
#
# The oracles are independent of the code under test: the noise-free scene
# of scene.awk (exact 3-D points and their projections, in awk's doubles),
# awk re-computations of err_px2 and of the projections of X from the camera
# files, and the input files themselves for row counts and order.  Every
# case exits 0 when all its assertions hold, 1 with a message otherwise.

case_name=$1
OPTRI=$2
HOUSE=$3
WORK=$4
SRC=$5
DEMO=${6:-}

fail() {
    echo "FAIL [$case_name]: $*" >&2
    exit 1
}

note() {
    echo "[$case_name] $*"
}

rm -rf "$WORK"
mkdir -p "$WORK" || fail "cannot create $WORK"
cd "$WORK" || fail "cannot enter $WORK"

# run OUT ERR ARGS...: run optri, stdout to OUT, stderr to ERR, status in rc.
run() {
    _out=$1
    _err=$2
    shift 2
    "$OPTRI" "$@" >"$_out" 2>"$_err"
    rc=$?
}

# scene N: the noise-free scene with N tracks in the current directory.
scene() {
    awk -v dir=. -v n="$1" -f "$SRC/scene.awk" || fail "scene.awk failed"
}

rows() {
    awk 'END { print NR - 1 }' "$1"
}

expect_rc() {
    [ "$rc" -eq "$1" ] || fail "$2: exit status $rc, expected $1 (stderr: $(head -c 400 err.txt))"
}

# check_truth CSV TRUTH TOL: every row is the truth row of the same number to
# TOL relative (|X - X_true| <= TOL |X_true|).  Prints the worst error.
check_truth() {
    awk -F, -v tol="$3" '
        FNR == 1 { file++ }
        file == 1 {
            split($0, t, " ")
            tx[FNR] = t[1]; ty[FNR] = t[2]; tz[FNR] = t[3]; nt = FNR
            next
        }
        FNR == 1 { next }
        {
            i = FNR - 1
            if (i > nt) { printf "row %d has no truth row\n", i; bad = 1; exit }
            dx = $1 - tx[i]; dy = $2 - ty[i]; dz = $3 - tz[i]
            d = sqrt(dx * dx + dy * dy + dz * dz)
            s = sqrt(tx[i] * tx[i] + ty[i] * ty[i] + tz[i] * tz[i])
            r = d / s
            # (r <= tol) is false for NaN: a NaN row fails too.
            if (!(r <= tol)) {
                printf "row %d: X=(%s,%s,%s) truth=(%s,%s,%s) rel err %g\n", i, $1, $2, $3,
                       tx[i], ty[i], tz[i], r
                bad = 1
            }
            if (r > worst) worst = r
            n++
        }
        END {
            if (!bad && n != nt) { printf "%d rows for %d truth rows\n", n, nt; bad = 1 }
            if (!bad) printf "worst relative error %g over %d rows\n", worst, n
            exit bad
        }' "$2" "$1"
}

# BAD_ROW: an awk function, is_bad(), true for a complete bad_input row of a
# two-view CSV (all ten columns, NaN everywhere but iterations 0).
BAD_ROW='function is_bad(   i) {
    if (NF != 10 || $5 != "0" || $6 != "bad_input") return 0
    for (i = 1; i <= NF; i++) if (i != 5 && i != 6 && $i != "nan") return 0
    return 1
}'

# ---------------------------------------------------------------------------

t_header_names_six_columns_then_two_per_view() {
    scene 20
    run out3.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "three views"
    run out2.csv err.txt triangulate -c cam0.P -c cam1.P pts2.txt
    expect_rc 0 "two views"
    [ "$(head -n 1 out3.csv)" = "X,Y,Z,err_px2,iterations,status,x0,y0,x1,y1,x2,y2" ] ||
        fail "three-view header is '$(head -n 1 out3.csv)'"
    [ "$(head -n 1 out2.csv)" = "X,Y,Z,err_px2,iterations,status,x0,y0,x1,y1" ] ||
        fail "two-view header is '$(head -n 1 out2.csv)'"
    awk -F, 'NF != 12 { printf "out3 line %d has %d fields\n", NR, NF; exit 1 }' out3.csv ||
        fail "three-view column count"
    awk -F, 'NF != 10 { printf "out2 line %d has %d fields\n", NR, NF; exit 1 }' out2.csv ||
        fail "two-view column count"
    [ "$(rows out3.csv)" -eq 20 ] || fail "three views: $(rows out3.csv) rows for 20 tracks"
}

t_noise_free_tracks_recover_X_to_nine_digits() {
    scene 200
    for method in optimal linear; do
        run o3.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P --method $method pts3.txt
        expect_rc 0 "$method, three views"
        check_truth o3.csv truth.txt 1e-9 || fail "$method, three views: X not recovered"
        run o2.csv err.txt triangulate -c cam0.P -c cam1.P --method $method pts2.txt
        expect_rc 0 "$method, two views"
        check_truth o2.csv truth.txt 1e-9 || fail "$method, two views: X not recovered"
        # Exact projections: the corrected points are the observed ones.
        for f in o3.csv o2.csv; do
            awk -F, 'NR > 1 && !($4 < 1e-12) { printf "row %d err_px2 %s\n", NR - 1, $4; exit 1 }' \
                $f || fail "$method $f: err_px2 of exact data is not ~0"
        done
    done
}

t_noise_free_tracks_report_ok() {
    scene 200
    for method in optimal linear; do
        for views in 3 2; do
            if [ $views -eq 3 ]; then
                run o.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P --method $method \
                    pts3.txt
            else
                run o.csv err.txt triangulate -c cam0.P -c cam1.P --method $method pts2.txt
            fi
            expect_rc 0 "$method, $views views"
            awk -F, '
                NR > 1 && $6 != "ok" {
                    n++
                    if (!first) first = NR - 1 ": " $6 " after " $5 " iterations"
                }
                END {
                    if (n) { printf "%d rows not ok, first row %s\n", n, first; exit 1 }
                }' o.csv ||
                fail "$method, $views views: exact data must be ok"
        done
    done
}

t_point_behind_a_camera_reports_behind_camera() {
    # scene.awk checks that these points are behind camera 1 and in front of
    # cameras 0 and 2.
    scene 1
    for method in optimal linear; do
        run o3.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P --method $method behind3.txt
        expect_rc 0 "$method, three views"
        run o2.csv err.txt triangulate -c cam0.P -c cam1.P --method $method behind2.txt
        expect_rc 0 "$method, two views"
        for f in o3.csv o2.csv; do
            [ "$(rows $f)" -eq 3 ] || fail "$method $f: $(rows $f) rows for 3 tracks"
            awk -F, '
                NR > 1 && $6 != "behind_camera" { printf "row %d: %s\n", NR - 1, $6; exit 1 }' $f ||
                fail "$method $f: a point behind camera 1 is not behind_camera"
        done
    done
}

t_numbers_are_printed_with_17_significant_digits() {
    # Reprinting a field with %.17g gives the same text only if the field was
    # already printed with 17 significant digits (e.g. %.6g's "1.23457"
    # comes back as "1.2345700000000001").  Integers (iterations) excepted.
    scene 50
    run o.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "run"
    awk -F, 'NR > 1 {
            for (i = 1; i <= NF; i++) {
                if (i == 5 || i == 6) continue
                if (sprintf("%.17g", $i + 0) != $i) {
                    printf "row %d field %d: %s\n", NR - 1, i, $i
                    exit 1
                }
                n++
            }
        }
        END { if (n != 50 * 10) { printf "checked %d fields\n", n; exit 1 } }' o.csv ||
        fail "a number does not round-trip through %.17g"
}

t_bad_lines_get_bad_input_rows_in_place() {
    scene 4
    {
        sed -n 1p pts2.txt
        echo "1 2 3"
        echo "1 2 3 4 5"
        echo "abc def ghi jkl"
        echo "1 2 3 4x"
        echo "nan 1 2 3"
        echo "1 inf 2 3"
        echo "1 2 -Infinity 3"
        echo "1e999 2 3 4"
        echo "1,,2,3,4"
        echo "1,2,3,"
        echo ",1,2,3"
        sed -n 2p pts2.txt
        echo "x0,y0,x1,y1"
        sed -n 3p pts2.txt
        printf '1 2 3\000 4\n'
        sed -n 4p pts2.txt
    } >in.txt
    run o.csv err.txt triangulate -c cam0.P -c cam1.P in.txt
    expect_rc 0 "bad lines are not fatal"
    [ "$(rows o.csv)" -eq 17 ] || fail "$(rows o.csv) rows for 17 input lines"
    awk -F, "$BAD_ROW"'
        NR == 1 { next }
        {
            i = NR - 1
            good = (i == 1 || i == 13 || i == 15 || i == 17)
            if (good && $6 != "ok") { printf "row %d: good line got %s\n", i, $6; exit 1 }
            if (!good && !is_bad()) { printf "row %d: bad line got: %s\n", i, $0; exit 1 }
        }' o.csv || fail "rows do not match lines"
    # The good rows are the right tracks, in order.
    awk -F, 'NR == 2 || NR == 14 || NR == 16 || NR == 18' o.csv >good.csv
    { echo "X,Y,Z"; cat good.csv; } >good_h.csv
    check_truth good_h.csv truth.txt 1e-9 || fail "good rows are not the good tracks in order"
    grep -q "bad_input" err.txt || fail "no warning about bad lines on stderr"
}

t_comments_and_blank_lines_are_skipped() {
    scene 3
    {
        echo "# a comment"
        sed -n 1p pts3.txt
        echo ""
        echo "   # an indented comment, 1 2 3 4 5 6"
        printf '   \t  \n'
        sed -n 2p pts3.txt
        printf '\r\n'
        echo "#"
        sed -n 3p pts3.txt
        echo "# trailing comment"
    } >in.txt
    run o.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P in.txt
    expect_rc 0 "run"
    run plain.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "plain run"
    [ "$(rows o.csv)" -eq 3 ] || fail "$(rows o.csv) rows for 3 tracks among comments"
    cmp -s o.csv plain.csv || fail "comments and blank lines changed the output"
    [ ! -s err.txt ] || fail "unexpected stderr: $(cat err.txt)"
}

t_commas_and_white_space_separate_alike() {
    scene 30
    run spaces.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "spaces"
    awk '{ gsub(/ /, ","); print }' pts3.txt >commas.txt
    awk '{ gsub(/ /, ", "); print }' pts3.txt >comma_space.txt
    awk '{ gsub(/ /, "\t"); print }' pts3.txt >tabs.txt
    awk '{ gsub(/ /, " ,\t "); printf "  %s \r\n", $0 }' pts3.txt >mixed_crlf.txt
    for f in commas comma_space tabs mixed_crlf; do
        run $f.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P $f.txt
        expect_rc 0 "$f"
        cmp -s $f.csv spaces.csv || fail "$f separators give a different output"
    done
    awk 'NR > 1 && $0 ~ /bad_input/ { exit 1 }' spaces.csv || fail "bad_input in the plain file"
}

t_stdin_and_file_give_identical_output() {
    scene 300
    run file.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "file"
    "$OPTRI" triangulate -c cam0.P -c cam1.P -c cam2.P <pts3.txt >redirect.csv 2>err.txt ||
        fail "stdin redirect failed"
    cat pts3.txt | "$OPTRI" triangulate -c cam0.P -c cam1.P -c cam2.P >pipe.csv 2>err.txt ||
        fail "stdin pipe failed"
    cat pts3.txt | "$OPTRI" triangulate -c cam0.P -c cam1.P -c cam2.P - >dash.csv 2>err.txt ||
        fail "'-' as the points file failed"
    [ "$(rows file.csv)" -eq 300 ] || fail "$(rows file.csv) rows"
    cmp -s file.csv redirect.csv || fail "stdin redirect differs from the file"
    cmp -s file.csv pipe.csv || fail "stdin pipe differs from the file"
    cmp -s file.csv dash.csv || fail "'-' differs from the file"
}

t_thread_count_does_not_change_the_output() {
    scene 9000
    run one.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "default threads"
    for n in 1 2 3 0; do
        run n.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P --threads $n pts3.txt
        expect_rc 0 "--threads $n"
        cmp -s n.csv one.csv || fail "--threads $n changed the output"
    done
    [ "$(rows one.csv)" -eq 9000 ] || fail "$(rows one.csv) rows"
}

t_output_option_writes_the_file() {
    scene 25
    run stdout.csv err.txt triangulate -c cam0.P -c cam1.P pts2.txt
    expect_rc 0 "stdout run"
    run nothing.txt err.txt triangulate -c cam0.P -c cam1.P -o out.csv pts2.txt
    expect_rc 0 "-o run"
    [ ! -s nothing.txt ] || fail "-o still wrote to stdout"
    cmp -s out.csv stdout.csv || fail "-o file differs from stdout output"
    run nothing.txt err.txt triangulate -c cam0.P -c cam1.P --output=long.csv pts2.txt
    expect_rc 0 "--output= run"
    cmp -s long.csv stdout.csv || fail "--output=FILE differs"
    run dash.csv err.txt triangulate -c cam0.P -c cam1.P -o - pts2.txt
    expect_rc 0 "-o - run"
    cmp -s dash.csv stdout.csv || fail "-o - does not write to stdout"
    # A failing run must not touch an existing output file.
    echo "keep me" >kept.csv
    run nothing.txt err.txt triangulate -c cam0.P -c missing.P -o kept.csv pts2.txt
    expect_rc 2 "missing camera"
    [ "$(cat kept.csv)" = "keep me" ] || fail "a failed run truncated the output file"
    # Nor may -o overwrite the input.
    cp pts2.txt same.txt
    run nothing.txt err.txt triangulate -c cam0.P -c cam1.P -o same.txt same.txt
    expect_rc 2 "-o equal to the points file"
    cmp -s same.txt pts2.txt || fail "-o destroyed the points file"
}

t_rows_follow_input_order_across_chunks() {
    # 10000 tracks (the batch chunk is 4096) with bad lines at and around the
    # chunk boundaries: every row must be its own line's result.
    scene 10000
    awk 'BEGIN { bad[1]; bad[4095]; bad[4096]; bad[4097]; bad[8192]; bad[8193] }
         { if ((NR in bad)) print "bad line " NR; print }
         END { print "1 2 3" }' pts2.txt >in.txt
    run o.csv err.txt triangulate -c cam0.P -c cam1.P in.txt
    expect_rc 0 "run"
    [ "$(rows o.csv)" -eq 10007 ] || fail "$(rows o.csv) rows for 10007 lines"
    awk -F, "$BAD_ROW"'
        FNR == 1 { file++ }
        file == 1 { is_bad_line[FNR] = ($0 ~ /^bad/ || split($0, w, " ") != 4); next }
        FNR == 1 { next }
        {
            i = FNR - 1
            if (is_bad_line[i] != is_bad()) {
                printf "row %d: line bad %d, row bad %d\n", i, is_bad_line[i], is_bad()
                exit 1
            }
            if (!is_bad()) print > "good.csv"
        }' in.txt o.csv || fail "bad rows are not where the bad lines are"
    { echo "X,Y,Z"; cat good.csv; } >good_h.csv
    check_truth good_h.csv truth.txt 1e-9 || fail "good rows are out of order"
}

t_long_lines_do_not_break_the_reader() {
    scene 3
    awk 'BEGIN {
        # 2 million fields, a 3-million-digit number, 1 MB of blanks before a
        # good track.
        s = "1"; for (i = 1; i < 21; i++) s = s s      # 2^20 ones
        line = ""
        for (i = 0; i < 2000000; i++) printf "1 "
        printf "\n"
        printf "%s%s%s\n", s, s, s
    }' >in.txt
    sed -n 1p pts2.txt >>in.txt
    awk 'BEGIN { s = " "; for (i = 1; i < 21; i++) s = s s; printf "%s", s }' >>in.txt
    sed -n 2p pts2.txt >>in.txt
    printf '%s' "$(sed -n 3p pts2.txt)" >>in.txt # no final newline
    run o.csv err.txt triangulate -c cam0.P -c cam1.P in.txt
    expect_rc 0 "run"
    [ "$(rows o.csv)" -eq 5 ] || fail "$(rows o.csv) rows for 5 lines"
    awk -F, "$BAD_ROW"'
        NR == 2 || NR == 3 { if (!is_bad()) { printf "row %d not bad_input\n", NR - 1; exit 1 } }
        NR >= 4 { if ($6 != "ok") { printf "row %d: %s\n", NR - 1, $6; exit 1 } }' o.csv ||
        fail "long lines misread"
    { echo "X,Y,Z"; sed -n '4,6p' o.csv; } >good_h.csv
    check_truth good_h.csv truth.txt 1e-9 || fail "tracks after long lines are wrong"
}

t_err_px2_is_the_distance_to_the_corrected_points() {
    house_tracks
    for views in 3 2; do
        for method in optimal linear; do
            house_run $views $method
            # Observed (input) and corrected (output) points, side by side.
            awk -F, -v views=$views '
                FNR == 1 { file++ }
                file == 1 { for (k = 1; k <= 2 * views; k++) obs[FNR, k] = $k; next }
                FNR == 1 { next }
                $6 == "bad_input" { printf "row %d bad_input\n", FNR - 1; exit 1 }
                {
                    e = 0
                    for (k = 1; k <= 2 * views; k++) { d = obs[FNR - 1, k] - $(6 + k); e += d * d }
                    if (!(abs(e - $4) <= 1e-9 * e + 1e-15)) {
                        printf "row %d: err_px2 %s, recomputed %.17g\n", FNR - 1, $4, e
                        exit 1
                    }
                    n++
                }
                function abs(x) { return x < 0 ? -x : x }
                END { if (n != 298) { printf "%d rows\n", n; exit 1 } }' \
                FS='[ ,]+' house$views.txt FS=, house${views}_$method.csv ||
                fail "$views views $method: err_px2 is not the sum of squared distances"
        done
    done
}

t_corrected_points_are_projections_of_X() {
    house_tracks
    for views in 3 2; do
        for method in optimal linear; do
            house_run $views $method
            awk -v views=$views '
                FNR == 1 { file++ }
                file <= views { for (j = 1; j <= 4; j++) P[file - 1, FNR - 1, j - 1] = $j; next }
                FNR == 1 { next }
                {
                    for (k = 0; k < views; k++) {
                        for (r = 0; r < 3; r++)
                            p[r] = P[k, r, 0] * $1 + P[k, r, 1] * $2 + P[k, r, 2] * $3 + P[k, r, 3]
                        dx = p[0] / p[2] - $(7 + 2 * k); dy = p[1] / p[2] - $(8 + 2 * k)
                        # 1e-6 px: rounding in X (|X| ~ 10) times the focal length.
                        if (!(dx * dx + dy * dy <= 1e-12)) {
                            printf "row %d view %d off by (%g,%g)\n", FNR - 1, k, dx, dy
                            exit 1
                        }
                    }
                    n++
                }
                END { if (n != 298) { printf "%d rows\n", n; exit 1 } }' \
                "$HOUSE/3D/house.000.P" "$HOUSE/3D/house.001.P" \
                $( [ $views -eq 3 ] && echo "$HOUSE/3D/house.002.P" ) \
                FS=, house${views}_$method.csv ||
                fail "$views views $method: corrected points are not the projections of X"
        done
    done
}

# cams V: the arguments -c cam0.P .. -c cam(V-1).P.
cams() {
    _k=0
    _c=""
    while [ $_k -lt "$1" ]; do
        _c="$_c -c cam$_k.P"
        _k=$((_k + 1))
    done
    echo "$_c"
}

# kcr SIGMA CSV VIEWS CAMS...: the covariance columns of CSV against
# sigma^2 (sum_k A_k^T A_k)^-1 recomputed here from the camera files at the
# row's X, over the views the input row (INPUT, read first) observes.
# SIGMA "est" uses each row's sqrt(err_px2 / (2n - 3)).
check_kcr() {
    _sigma=$1
    _in=$2
    _csv=$3
    _views=$4
    shift 4
    awk -v views="$_views" -v sigma="$_sigma" '
        FNR == 1 { file++ }
        file <= views { for (j = 1; j <= 4; j++) P[file - 1, FNR - 1, j - 1] = $j; next }
        file == views + 1 { for (k = 1; k <= NF; k++) obs[FNR, k] = $k; next }
        FNR == 1 { next }
        {
            i = FNR - 1
            for (a = 0; a < 3; a++) for (b = 0; b < 3; b++) H[a, b] = 0
            n = 0
            for (k = 0; k < views; k++) {
                if (obs[i, 2 * k + 1] == "*" || obs[i, 2 * k + 1] ~ /nan/) continue
                n++
                for (r = 0; r < 3; r++)
                    p[r] = P[k, r, 0] * $1 + P[k, r, 1] * $2 + P[k, r, 2] * $3 + P[k, r, 3]
                u = p[0] / p[2]; v = p[1] / p[2]
                for (c = 0; c < 3; c++) {
                    Au[c] = (P[k, 0, c] - u * P[k, 2, c]) / p[2]
                    Av[c] = (P[k, 1, c] - v * P[k, 2, c]) / p[2]
                }
                for (a = 0; a < 3; a++) for (b = 0; b < 3; b++) H[a, b] += Au[a] * Au[b] + Av[a] * Av[b]
            }
            det = H[0,0] * (H[1,1] * H[2,2] - H[1,2] * H[2,1]) - H[0,1] * (H[1,0] * H[2,2] - H[1,2] * H[2,0]) \
                + H[0,2] * (H[1,0] * H[2,1] - H[1,1] * H[2,0])
            s2 = sigma == "est" ? $4 / (2 * n - 3) : sigma * sigma
            # The adjugate over det, upper triangle in the columns order.
            V[0] = (H[1,1] * H[2,2] - H[1,2] * H[2,1]); V[1] = -(H[0,1] * H[2,2] - H[0,2] * H[2,1])
            V[2] = (H[0,1] * H[1,2] - H[0,2] * H[1,1]); V[3] = (H[0,0] * H[2,2] - H[0,2] * H[2,0])
            V[4] = -(H[0,0] * H[1,2] - H[0,2] * H[1,0]); V[5] = (H[0,0] * H[1,1] - H[0,1] * H[1,0])
            scale = 0
            for (m = 0; m < 6; m++) { V[m] *= s2 / det; scale = V[m] * V[m] > scale ? V[m] * V[m] : scale }
            scale = sqrt(scale)
            for (m = 0; m < 6; m++) {
                got = $(6 + 2 * views + 1 + m)
                d = got - V[m]; if (d < 0) d = -d
                # (d <= tol) is false for NaN: a NaN column fails too.
                if (!(d <= 1e-6 * scale + 1e-300)) {
                    printf "row %d column %d: %s, recomputed %.17g\n", i, m, got, V[m]
                    exit 1
                }
            }
            checked++
        }
        END { if (!checked) { print "no row checked"; exit 1 } }' \
        "$@" FS='[ ,]+' "$_in" FS=, "$_csv"
}

# noisy IN OUT: the tracks of IN with a deterministic +-0.3..1.2 px added to
# every coordinate, views marked missing ("*" or nan) kept as they are.
noisy() {
    awk '{
        for (k = 1; k <= NF; k++) {
            if ($k != "*" && $k !~ /nan/) $k = sprintf("%.17g", $k + (((NR * 7 + k * 13) % 10) - 4.5) / 4)
        }
        print
    }' "$1" >"$2"
}

t_n_view_noise_free_tracks_recover_X_and_are_ok() {
    awk -v dir=. -v n=100 -v views=8 -f "$SRC/scene.awk" || fail "scene.awk failed"
    mv pts8.txt all8.txt
    for v in 4 6 8; do
        awk -v v=$v '{ for (k = 1; k <= 2 * v; k++) printf "%s%s", $k, k < 2 * v ? " " : "\n" }' \
            all8.txt >pts$v.txt
        for method in optimal linear; do
            # shellcheck disable=SC2046
            run o.csv err.txt triangulate $(cams $v) --method $method pts$v.txt
            expect_rc 0 "$method, $v views"
            check_truth o.csv truth.txt 1e-9 || fail "$method, $v views: X not recovered"
            awk -F, -v v=$v 'NR == 1 && NF != 6 + 2 * v { print "header has " NF " fields"; exit 1 }
                NR > 1 && !($6 == "ok" && $4 < 1e-12) { print "row " NR - 1 ": " $6 ", err " $4; exit 1 }' \
                o.csv || fail "$method, $v views: exact tracks must be ok with err_px2 ~0"
        done
    done
}

t_missing_views_are_nan_or_star_pairs_and_left_out() {
    awk -v dir=. -v n=60 -v views=6 -f "$SRC/scene.awk" || fail "scene.awk failed"
    # Row i lacks view i % 6 ("*" on odd rows, nan on even ones), and every
    # third row view (i + 3) % 6 as well.
    awk '{
        a = (NR - 1) % 6; b = (NR + 2) % 6
        for (k = 0; k < 6; k++) {
            miss = k == a || (NR % 3 == 0 && k == b)
            printf "%s%s %s", k ? " " : "", miss ? (NR % 2 ? "*" : "nan") : $(2 * k + 1),
                   miss ? (NR % 2 ? "*" : "NaN") : $(2 * k + 2)
        }
        printf "\n"
    }' pts6.txt >part6.txt
    # shellcheck disable=SC2046
    run o.csv err.txt triangulate $(cams 6) part6.txt
    expect_rc 0 "partial tracks"
    check_truth o.csv truth.txt 1e-9 || fail "partial tracks: X not recovered"
    awk -F, 'NR > 1 {
        i = NR - 2; a = i % 6; b = (i + 3) % 6
        if ($6 != "ok") { print "row " i + 1 ": " $6; exit 1 }
        for (k = 0; k < 6; k++) {
            miss = k == a || ((i + 1) % 3 == 0 && k == b)
            if (miss != ($(7 + 2 * k) == "nan" && $(8 + 2 * k) == "nan")) {
                print "row " i + 1 " view " k ": corrected (" $(7 + 2 * k) ", " $(8 + 2 * k) ")"
                exit 1
            }
        }
    }' o.csv || fail "a missing view must have nan corrected columns, and only it"
    # A track that lacks view 3 only (input rows 4, 10, ...) gets what the
    # rig of the other five cameras gives it.
    awk 'NR % 6 == 4' part6.txt >lack3.txt
    awk '{ print $1, $2, $3, $4, $5, $6, $9, $10, $11, $12 }' lack3.txt >sub5.txt
    # shellcheck disable=SC2046
    run a.csv err.txt triangulate $(cams 6) lack3.txt
    expect_rc 0 "tracks lacking view 3"
    run b.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P -c cam4.P -c cam5.P sub5.txt
    expect_rc 0 "the five other cameras"
    [ "$(rows a.csv)" -eq 10 ] || fail "$(rows a.csv) tracks lack only view 3, expected 10"
    paste -d, a.csv b.csv | awk -F, 'NR > 1 {
        for (c = 1; c <= 4; c++) if ($c != $(18 + c)) { print "row " NR - 1 ": " $c " vs " $(18 + c); exit 1 }
    }' || fail "a track lacking view 3 differs from the five-camera rig's answer"
}

t_lone_nan_and_single_views_are_bad_input() {
    awk -v dir=. -v n=4 -v views=4 -f "$SRC/scene.awk" || fail "scene.awk failed"
    {
        sed -n 1p pts4.txt
        # view 1 has x but not y
        sed -n 2p pts4.txt | awk '{ $4 = "nan"; print }'
        # only view 2 observed
        sed -n 3p pts4.txt | awk '{ for (k = 1; k <= 8; k++) if (k < 5 || k > 6) $k = "*"; print }'
        # Inf stays an error, * in one coordinate too
        sed -n 4p pts4.txt | awk '{ $1 = "inf"; print }'
        sed -n 4p pts4.txt | awk '{ $8 = "*"; print }'
    } >bad4.txt
    # shellcheck disable=SC2046
    run o.csv err.txt triangulate $(cams 4) bad4.txt
    expect_rc 0 "bad rows"
    [ "$(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)" = "ok bad_input bad_input bad_input bad_input " ] ||
        fail "statuses $(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)"
    grep -q "line 2: view 1 has one coordinate missing" err.txt ||
        fail "the warning does not name the first bad line and why: $(cat err.txt)"
}

t_covariance_columns_are_the_kcr_bound() {
    awk -v dir=. -v n=40 -v views=5 -f "$SRC/scene.awk" || fail "scene.awk failed"
    awk '{ if (NR % 2) { $3 = "*"; $4 = "*" } print }' pts5.txt >half5.txt
    noisy half5.txt n5.txt
    # shellcheck disable=SC2046
    run o.csv err.txt triangulate $(cams 5) --covariance --sigma 0.7 n5.txt
    expect_rc 0 "--covariance --sigma 0.7"
    [ "$(head -n 1 o.csv)" = "X,Y,Z,err_px2,iterations,status,x0,y0,x1,y1,x2,y2,x3,y3,x4,y4,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz" ] ||
        fail "header is '$(head -n 1 o.csv)'"
    # shellcheck disable=SC2046
    check_kcr 0.7 n5.txt o.csv 5 cam0.P cam1.P cam2.P cam3.P cam4.P ||
        fail "the covariance is not sigma^2 (sum A^T A)^-1"
    # shellcheck disable=SC2046
    run e.csv err.txt triangulate $(cams 5) --covariance n5.txt
    expect_rc 0 "--covariance"
    check_kcr est n5.txt e.csv 5 cam0.P cam1.P cam2.P cam3.P cam4.P ||
        fail "the estimated covariance does not use err_px2 / (2n - 3)"
    # shellcheck disable=SC2046
    run o.csv err.txt triangulate $(cams 5) n5.txt
    [ "$(head -n 1 o.csv | awk -F, '{ print NF }')" -eq 16 ] || fail "columns without --covariance"
    # shellcheck disable=SC2046
    expect_usage_error "--sigma without --covariance" triangulate $(cams 5) --sigma 1 n5.txt
    # shellcheck disable=SC2046
    expect_usage_error "--sigma negative" triangulate $(cams 5) --covariance --sigma -1 n5.txt
    grep -q "sigma must be 0 (estimated from each point's residual) or from 1e-6 to 1e6 pixels" err.txt ||
        fail "the rule is not quoted: $(cat err.txt)"
    # shellcheck disable=SC2046
    expect_usage_error "--sigma nan" triangulate $(cams 5) --covariance --sigma nan n5.txt
}

# The wrong view of a track left out and named: view 2 of every odd row is
# 80 px off.  The oracle is the same track with view 2 marked missing, run
# without a rule: the robust row must be that row (X, err_px2), with
# views 59 (all six but view 2) and rejected 4; the even rows are as today.
t_robust_leaves_out_the_wrong_view_and_names_it() {
    awk -v dir=. -v n=40 -v views=6 -f "$SRC/scene.awk" || fail "scene.awk failed"
    noisy pts6.txt n6.txt
    awk '{ if (NR % 2) $5 = sprintf("%.17g", $5 + 80); print }' n6.txt >bad6.txt
    awk '{ if (NR % 2) { $5 = "*"; $6 = "*" } print }' n6.txt >miss6.txt
    # shellcheck disable=SC2046
    run plain.csv err.txt triangulate $(cams 6) n6.txt
    # shellcheck disable=SC2046
    run left.csv err.txt triangulate $(cams 6) miss6.txt
    for rule in "--robust 5" "--robust-sigma 1" "--robust-sigma 1 --confidence 0.9999 --max-rejected 1"; do
        # shellcheck disable=SC2046,SC2086
        run r.csv err.txt triangulate $(cams 6) $rule bad6.txt
        expect_rc 0 "$rule"
        [ "$(head -n 1 r.csv)" = "$(head -n 1 plain.csv),views,rejected" ] ||
            fail "$rule: header is '$(head -n 1 r.csv)'"
        awk -F, -v rule="$rule" '
            FNR == 1 { file++; next }
            file == 1 { plain[FNR] = $1 "," $2 "," $3 "," $4 "," $6; next }
            file == 2 { left[FNR] = $1 "," $2 "," $3 "," $4; next }
            {
                odd = (FNR - 1) % 2
                want = odd ? left[FNR] ",views_left_out,59,4" : plain[FNR] ",63,0"
                got = $1 "," $2 "," $3 "," $4 "," $6 "," $19 "," $20
                if (got != want) { printf "%s, row %d: %s, expected %s\n", rule, FNR - 1, got, want; exit 1 }
                checked++
            }
            END { if (checked != 40) { print "checked " checked " rows"; exit 1 } }' \
            plain.csv left.csv r.csv || fail "$rule: not the answer of the views that agree"
    done
    # shellcheck disable=SC2046
    expect_usage_error "--robust 0" triangulate $(cams 6) --robust 0 n6.txt
    grep -q "robust must be finite and > 0" err.txt || fail "the rule is not quoted: $(cat err.txt)"
    # shellcheck disable=SC2046
    expect_usage_error "--confidence without --robust-sigma" triangulate $(cams 6) --robust 3 \
        --confidence 0.9 n6.txt
    # shellcheck disable=SC2046
    expect_usage_error "--confidence 1" triangulate $(cams 6) --robust-sigma 1 --confidence 1 n6.txt
    # shellcheck disable=SC2046
    expect_usage_error "--max-rejected alone" triangulate $(cams 6) --max-rejected 1 n6.txt
    # shellcheck disable=SC2046
    expect_usage_error "both rules" triangulate $(cams 6) --robust 3 --robust-sigma 1 n6.txt
    # With issue 21's columns and flag: angle_deg after views,rejected, and
    # small_angle outranks views_left_out, whose rejected column stays.
    # shellcheck disable=SC2046
    run ra.csv err.txt triangulate $(cams 6) --robust 5 --angle --min-angle 180 bad6.txt
    expect_rc 0 "--robust 5 --angle --min-angle 180"
    [ "$(head -n 1 ra.csv)" = "$(head -n 1 plain.csv),views,rejected,angle_deg" ] ||
        fail "--robust --angle: header is '$(head -n 1 ra.csv)'"
    awk -F, 'NR > 1 {
            want = (NR - 1) % 2 ? "small_angle,59,4" : "small_angle,63,0"
            got = $6 "," $19 "," $20
            if (got != want || $21 == "nan" || NF != 21) { printf "row %d: %s\n", NR - 1, $0; exit 1 }
        }' ra.csv || fail "--robust --angle --min-angle: not small_angle with the rejected view"
}

# Issue 21, points 2 and 3: sigma has the core's range, the same on every
# face; 0 is "estimate", as no --sigma (and as Python's sigma=0).
t_sigma_outside_its_range_is_a_usage_error_and_zero_estimates() {
    awk -v dir=. -v n=10 -v views=4 -f "$SRC/scene.awk" || fail "scene.awk failed"
    noisy pts4.txt n4.txt
    for s in 1e-300 1e300 inf 1e-7 2e6; do
        # shellcheck disable=SC2046
        expect_usage_error "--sigma $s" triangulate $(cams 4) --covariance --sigma $s n4.txt
        grep -q "from 1e-6 to 1e6 pixels" err.txt || fail "--sigma $s: $(cat err.txt)"
    done
    # shellcheck disable=SC2046
    run a.csv err.txt triangulate $(cams 4) --covariance --sigma 0 n4.txt
    expect_rc 0 "--sigma 0"
    # shellcheck disable=SC2046
    run b.csv err.txt triangulate $(cams 4) --covariance n4.txt
    cmp -s a.csv b.csv || fail "--sigma 0 is not the estimate"
    for s in 1e-6 1e6; do
        # shellcheck disable=SC2046
        run c.csv err.txt triangulate $(cams 4) --covariance --sigma $s n4.txt
        expect_rc 0 "--sigma $s"
        check_kcr $s n4.txt c.csv 4 cam0.P cam1.P cam2.P cam3.P || fail "--sigma $s: not sigma^2 (sum A^T A)^-1"
    done
}

# Issue 21, point 4: --angle adds angle_deg, the largest angle between the
# track's rays, recomputed here from the centres (the P files are K [I | t],
# centre -t); --min-angle flags the ok tracks below it as small_angle.
t_angle_column_and_min_angle_flag() {
    printf '600 0 500 100\n0 600 500 2500\n0 0 1 5\n' >c0.P
    printf '600 0 500 2500\n0 600 500 2500\n0 0 1 5\n' >c1.P
    printf '600 0 500 2530\n0 600 500 2500\n0 0 1 5\n' >c2.P
    # X = (0.2, -0.1, 0.4) in views 0, 1, 2, then in views 1, 2 only (0.05 apart).
    printf '77.9 488.7 522.4 488.8 525.9 488.9\n* * 522.3 488.9 525.8 488.8\n' >t.txt
    run o.csv err.txt triangulate -c c0.P -c c1.P -c c2.P --angle --covariance t.txt
    expect_rc 0 "--angle"
    [ "$(head -n 1 o.csv | awk -F, '{ print $NF }')" = "angle_deg" ] || fail "header $(head -n 1 o.csv)"
    awk -F, 'NR > 1 {
            X = $1; Y = $2; Z = $3
            split("4 0 -5 0 0 -5 -0.05 0 -5", C, " ")
            best = -1
            for (i = 0; i < 3; i++) for (j = i + 1; j < 3; j++) {
                if (NR == 3 && i == 0) continue
                ax = X - C[3*i+1]; ay = Y - C[3*i+2]; az = Z - C[3*i+3]
                bx = X - C[3*j+1]; by = Y - C[3*j+2]; bz = Z - C[3*j+3]
                cx = ay*bz - az*by; cy = az*bx - ax*bz; cz = ax*by - ay*bx
                a = atan2(sqrt(cx*cx + cy*cy + cz*cz), ax*bx + ay*by + az*bz) * 45 / atan2(1, 1)
                if (a > best) best = a
            }
            d = $NF - best; if (d < 0) d = -d
            if (!(d <= 1e-9 * best)) { printf "row %d: angle %s, recomputed %.17g\n", NR, $NF, best; exit 1 }
        }' o.csv || fail "angle_deg is not the largest angle between the rays"
    [ "$(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)" = "ok ok " ] || fail "statuses without --min-angle"
    run o.csv err.txt triangulate -c c0.P -c c1.P -c c2.P --min-angle 2 t.txt
    expect_rc 0 "--min-angle 2"
    [ "$(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)" = "ok small_angle " ] ||
        fail "statuses with --min-angle 2: $(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)"
    expect_usage_error "--min-angle 181" triangulate -c c0.P -c c1.P -c c2.P --min-angle 181 t.txt
    grep -q "min-angle must be from 0 to 180 degrees" err.txt || fail "the rule is not quoted: $(cat err.txt)"
}

# Issue 21, point 1: a track seen only in two views of one centre (cameras
# 0 and 1 differ in focal length only) is degenerate, and its covariance
# columns are nan; a track of views 0, 2, 3 has a finite one.
t_track_in_two_views_of_one_centre_has_nan_covariance() {
    printf '600 0 500 2500\n0 600 500 2500\n0 0 1 5\n' >c0.P
    printf '800 0 500 2500\n0 800 500 2500\n0 0 1 5\n' >c1.P
    printf '600 0 500 100\n0 600 500 2500\n0 0 1 5\n' >c2.P
    printf '600 0 500 4900\n0 600 500 1900\n0 0 1 5\n' >c3.P
    printf '522.5 488.6 529.2 485.5 * * * *\n522.3 488.9 * * 77.9 488.7 966.5 377.9\n' >t.txt
    for s in "" "--sigma 0.5"; do
        # shellcheck disable=SC2086
        run o.csv err.txt triangulate -c c0.P -c c1.P -c c2.P -c c3.P --covariance $s t.txt
        expect_rc 0 "--covariance $s"
        [ "$(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)" = "degenerate ok " ] ||
            fail "statuses $(awk -F, 'NR > 1 { printf "%s ", $6 }' o.csv)"
        awk -F, 'NR == 2 { for (m = 15; m <= 20; m++) if ($m != "nan") exit 1 }
                 NR == 3 { for (m = 15; m <= 20; m++) if ($m == "nan") exit 1 }' o.csv ||
            fail "covariance $s: $(sed -n 2,3p o.csv)"
    done
}

t_house_every_observed_view_optimal_not_above_linear() {
    [ -r "$HOUSE/2D/house.nview-corners" ] || fail "no Model House data in $HOUSE"
    # Every track with all its views, the missing ones "* *" or "nan nan".
    awk 'FNR == 1 { f++ }
         f <= 10 { x[f - 1, FNR - 1] = $1; y[f - 1, FNR - 1] = $2; next }
         {
             line = ""
             for (k = 0; k < 10; k++) {
                 c = $(k + 1)
                 p = c >= 0 ? x[k, c] " " y[k, c] : (FNR % 2 ? "* *" : "nan nan")
                 line = line (k ? " " : "") p
             }
             print line
         }' "$HOUSE"/2D/house.00[0-9].corners "$HOUSE/2D/house.nview-corners" >house10.txt
    [ "$(wc -l <house10.txt)" -eq 672 ] || fail "expected 672 house tracks (NOTES.md)"
    set --
    for k in 0 1 2 3 4 5 6 7 8 9; do
        set -- "$@" -c "$HOUSE/3D/house.00$k.P"
    done
    for m in optimal linear; do
        run h_$m.csv err.txt triangulate "$@" --method $m house10.txt
        expect_rc 0 "house, every view, $m"
    done
    paste -d, h_optimal.csv h_linear.csv | awk -F, 'NR > 1 {
        if ($6 != "ok") { print "row " NR - 1 ": " $6; exit 1 }
        if (!($4 <= $30 * (1 + 1e-12))) { print "row " NR - 1 ": optimal " $4 " > linear " $30; exit 1 }
        so += $4; sl += $30; n++
    }
    END { printf "house, every observed view: %d tracks, mean err_px2 optimal %.6f, linear %.6f\n", n, so / n, sl / n }' ||
        fail "the optimum is above the linear error, or not ok"
}

t_optimal_error_is_not_above_linear_on_house_tracks() {
    house_tracks
    for views in 3 2; do
        house_run $views optimal
        house_run $views linear
        awk -F, -v views=$views '
            FNR == 1 { file++; next }
            file == 1 { opt[FNR] = $4; ost[FNR] = $6; oit[FNR] = $5; next }
            {
                i = FNR - 1
                if (ost[FNR] == "bad_input" || $6 == "bad_input") {
                    printf "row %d bad_input\n", i
                    exit 1
                }
                if ($5 != 0) { printf "linear row %d has %s iterations\n", i, $5; exit 1 }
                if (!(oit[FNR] >= 1)) {
                    printf "optimal row %d has %s iterations\n", i, oit[FNR]
                    exit 1
                }
                # Equal minima differ by rounding only: 1e-9 relative.
                if (!(opt[FNR] <= $4 * (1 + 1e-9) + 1e-15)) {
                    printf "row %d: optimal %s > linear %s\n", i, opt[FNR], $4
                    exit 1
                }
                so += opt[FNR]; sl += $4; n++
            }
            END {
                if (n != 298) { printf "%d rows\n", n; exit 1 }
                printf "%d views: mean err_px2 optimal %.6g, linear %.6g\n", views, so / n, sl / n
                if (!(so < sl)) exit 1
            }' house${views}_optimal.csv house${views}_linear.csv ||
            fail "$views views: optimal err_px2 above linear"
    done
}

t_house_demo_prints_the_comparison_table() {
    [ -n "$DEMO" ] || fail "no demo script given"
    sh "$DEMO" "$OPTRI" "$HOUSE" demo >table.txt 2>err.txt || fail "demo failed: $(cat err.txt)"
    cat table.txt
    for views in 3 2; do
        for method in optimal linear; do
            grep -q "^$views  *$method  *298 " table.txt ||
                fail "no $views-view $method row of 298 tracks"
        done
    done
    # The demo's mean is the mean of the CSV it wrote.
    mean=$(awk -F, 'NR > 1 { s += $4; n++ } END { printf "%.6f", s / n }' demo/house3_optimal.csv)
    grep -q "^3  *optimal  *298  *$mean " table.txt || fail "demo mean is not $mean"
}

# ---- missing / bad camera files, usage -------------------------------------

# expect_camera_error FILE WORD ARGS...: exit 2, stderr names FILE and WORD.
expect_camera_error() {
    _file=$1
    _word=$2
    shift 2
    run out.csv err.txt triangulate "$@"
    expect_rc 2 "$_file"
    grep -q -F "$_file" err.txt || fail "stderr does not name $_file: $(cat err.txt)"
    grep -q -i -e "$_word" err.txt || fail "stderr does not say '$_word': $(cat err.txt)"
    [ ! -s out.csv ] || fail "rows written despite a bad camera"
}

t_missing_camera_file_exits_2_naming_it() {
    scene 3
    expect_camera_error no_such.P "cannot open" -c cam0.P -c no_such.P pts2.txt
    expect_camera_error no_such.P "cannot open" -c no_such.P -c cam1.P pts2.txt
    mkdir dir.P
    expect_camera_error dir.P "read" -c cam0.P -c dir.P pts2.txt
}

t_unparsable_camera_file_exits_2_naming_it() {
    scene 3
    printf '1 2 3 4\n5 six 7 8\n9 10 11 12\n' >word.P
    expect_camera_error word.P "not a number" -c cam0.P -c word.P pts2.txt
    printf '1 2 3\n4 5 6\n7 8 9\n' >three_by_three.P
    expect_camera_error three_by_three.P "expected 4 numbers, found 3" \
        -c cam0.P -c three_by_three.P pts2.txt
    # The transpose holds twelve numbers too: four lines of three.
    awk '{ for (j = 1; j <= 4; j++) a[NR, j] = $j }
         END { for (j = 1; j <= 4; j++) print a[1, j], a[2, j], a[3, j] }' cam1.P >transposed.P
    expect_camera_error transposed.P "expected 4 numbers" -c cam0.P -c transposed.P pts2.txt
    { cat cam1.P; echo "0 0 0 1"; } >four_rows.P
    expect_camera_error four_rows.P "more than three rows" -c cam0.P -c four_rows.P pts2.txt
    head -n 2 cam1.P >two_rows.P
    expect_camera_error two_rows.P "found 2 rows" -c cam0.P -c two_rows.P pts2.txt
    : >empty.P
    expect_camera_error empty.P "found 0 rows" -c cam0.P -c empty.P pts2.txt
    printf '1 2 3 4\n5 nan 7 8\n9 10 11 12\n' >nan.P
    expect_camera_error nan.P "not finite" -c cam0.P -c nan.P pts2.txt
    { sed -n 1p cam1.P; echo "1 2 3 inf"; sed -n 3p cam1.P; } >inf.P
    expect_camera_error inf.P "not finite" -c cam0.P -c cam1.P -c inf.P pts3.txt
    printf '1 2 3 4 5\n5 6 7 8\n9 10 11 12\n' >five.P
    expect_camera_error five.P "found 5" -c five.P -c cam1.P pts2.txt
    # Commas and comments are fine in a camera file: the Oxford format plus.
    awk 'BEGIN { print "# camera 1" } { $1 = $1; gsub(/ /, ", "); print }' cam1.P >commas.P
    run a.csv err.txt triangulate -c cam0.P -c commas.P pts2.txt
    expect_rc 0 "camera with commas and a comment"
    run b.csv err.txt triangulate -c cam0.P -c cam1.P pts2.txt
    cmp -s a.csv b.csv || fail "commas in a camera file changed the output"
}

t_rank_deficient_camera_exits_2_naming_it() {
    scene 3
    # Third row = first + second: rank 2.
    awk '{ for (j = 1; j <= 4; j++) a[NR, j] = $j }
         END { for (i = 1; i <= 2; i++) print a[i, 1], a[i, 2], a[i, 3], a[i, 4]
               printf "%.17g %.17g %.17g %.17g\n", a[1, 1] + a[2, 1], a[1, 2] + a[2, 2],
                      a[1, 3] + a[2, 3], a[1, 4] + a[2, 4] }' \
        cam1.P >rank2.P
    expect_camera_error rank2.P "rank" -c cam0.P -c rank2.P pts2.txt
    printf '0 0 0 0\n0 0 0 0\n0 0 0 0\n' >zero.P
    expect_camera_error zero.P "rank" -c cam0.P -c cam1.P -c zero.P pts3.txt
    printf '1 0 0 0\n0 1 0 0\n0 0 0 0\n' >rank2b.P
    expect_camera_error rank2b.P "rank" -c rank2b.P -c cam1.P pts2.txt
}

t_coincident_camera_centres_exit_2() {
    scene 3
    run out.csv err.txt triangulate -c cam0.P -c cam0.P pts2.txt
    expect_rc 2 "the same camera twice"
    grep -q -i "coincide" err.txt || fail "stderr does not say the centres coincide: $(cat err.txt)"
    # Same centre, another focal length: P' = diag(1.5, 1.5, 1) P.  F is zero
    # only to rounding here, unlike for an exact copy.
    awk '{ if (NR < 3) for (j = 1; j <= 4; j++) $j = sprintf("%.17g", 1.5 * $j); print }' \
        cam1.P >zoomed.P
    run out.csv err.txt triangulate -c cam1.P -c zoomed.P pts2.txt
    expect_rc 2 "two views: a camera and its zoomed copy"
    grep -q -i "coincide" err.txt || fail "stderr does not say the centres coincide: $(cat err.txt)"
    [ ! -s out.csv ] || fail "rows written for a degenerate rig"
    run out.csv err.txt triangulate -c cam1.P -c zoomed.P -c cam1.P pts3.txt
    expect_rc 2 "three views with one centre"
    grep -q -i "coincide" err.txt || fail "stderr does not say the centres coincide: $(cat err.txt)"
    # Two of three suffice for the optimal method (optri_rig_supports)...
    run out.csv err.txt triangulate -c cam0.P -c cam1.P -c zoomed.P pts3.txt
    expect_rc 2 "three views, two sharing a centre"
    grep -q -i "coincide" err.txt || fail "stderr does not say the centres coincide: $(cat err.txt)"
    # ...but the linear method needs only two distinct centres: the third view
    # fixes every point, and the scene's points come back.
    run out.csv err.txt triangulate --method linear -c cam0.P -c cam1.P -c zoomed.P pts3.txt
    expect_rc 0 "linear, three views, two sharing a centre"
    awk -F, 'NR > 1 && $6 != "ok" { bad++ } END { exit bad > 0 }' out.csv ||
        fail "linear with one distinct third view: not every row ok"
    run out.csv err.txt triangulate --method linear -c cam1.P -c zoomed.P -c cam1.P pts3.txt
    expect_rc 2 "linear, three views with one centre"
    grep -q -i "coincide" err.txt || fail "stderr does not say the centres coincide: $(cat err.txt)"
    # From four views on the optimal method needs two distinct centres only:
    # views 1 and 2 share one (the zoomed copy sees 1.5 times the pixels).
    awk -v dir=. -v n=20 -v views=4 -f "$SRC/scene.awk" || fail "scene.awk failed"
    awk '{ print $1, $2, $3, $4, 1.5 * $3, 1.5 * $4, $7, $8 }' OFMT=%.17g CONVFMT=%.17g pts4.txt \
        >twin4.txt
    run out.csv err.txt triangulate -c cam0.P -c cam1.P -c zoomed.P -c cam3.P twin4.txt
    expect_rc 0 "optimal, four views, two sharing a centre"
    check_truth out.csv truth.txt 1e-9 || fail "four views, two sharing a centre: X not recovered"
    awk -F, 'NR > 1 && $6 != "ok" { bad++ } END { exit bad > 0 }' out.csv ||
        fail "four views, two sharing a centre: not every row ok"
}

# expect_usage_error WHAT ARGS...: exit 2 and the usage on stderr.
expect_usage_error() {
    _what=$1
    shift
    run out.txt err.txt "$@"
    expect_rc 2 "$_what"
    grep -q "Usage: optri triangulate" err.txt || fail "$_what: no usage on stderr: $(cat err.txt)"
    [ ! -s out.txt ] || fail "$_what: wrote to stdout"
}

t_usage_errors_exit_2_with_the_usage() {
    scene 3
    cp cam0.P cam3.P
    expect_usage_error "no arguments"
    expect_usage_error "unknown command" trianglate -c cam0.P -c cam1.P pts2.txt
    expect_usage_error "no camera" triangulate pts2.txt
    expect_usage_error "one camera" triangulate -c cam0.P pts2.txt
    expect_usage_error "unknown method" triangulate -c cam0.P -c cam1.P --method best pts2.txt
    expect_usage_error "f0 zero" triangulate -c cam0.P -c cam1.P --f0 0 pts2.txt
    expect_usage_error "f0 negative" triangulate -c cam0.P -c cam1.P --f0 -600 pts2.txt
    expect_usage_error "f0 nan" triangulate -c cam0.P -c cam1.P --f0 nan pts2.txt
    # Outside the documented range, which the message states (issue 11.5).
    expect_usage_error "f0 1e15" triangulate -c cam0.P -c cam1.P --f0 1e15 pts2.txt
    grep -q "f0 must be from 1e-6 to 1e9" err.txt || fail "f0 1e15: range not named: $(cat err.txt)"
    expect_usage_error "f0 1e-9" triangulate -c cam0.P -c cam1.P --f0 1e-9 pts2.txt
    expect_usage_error "f0 text" triangulate -c cam0.P -c cam1.P --f0 6OO pts2.txt
    expect_usage_error "threads negative" triangulate -c cam0.P -c cam1.P --threads -1 pts2.txt
    expect_usage_error "threads text" triangulate -c cam0.P -c cam1.P --threads two pts2.txt
    # The core's limit (OPTRI_MAX_THREADS, 64), not a limit of the CLI's own.
    expect_usage_error "threads above the core's limit" triangulate -c cam0.P -c cam1.P \
        --threads 65 pts2.txt
    grep -q "from 0 to 64" err.txt || fail "--threads 65: the limit is not named: $(cat err.txt)"
    expect_usage_error "threads far above" triangulate -c cam0.P -c cam1.P \
        --threads 99999999999999999999 pts2.txt
    run out.csv err.txt triangulate -c cam0.P -c cam1.P --threads 64 pts2.txt
    expect_rc 0 "--threads 64"
    expect_usage_error "unknown option" triangulate -c cam0.P -c cam1.P --fast pts2.txt
    expect_usage_error "missing value" triangulate -c cam0.P -c cam1.P pts2.txt --camera
    expect_usage_error "two points files" triangulate -c cam0.P -c cam1.P pts2.txt pts3.txt
    # One camera more than the optimal method serves, by the count the help
    # states (the core's optri_method_max_views), while that is below the
    # rig's capacity.
    run help.txt err.txt --help
    max=$(sed -n 's/.*: 2 to \([0-9]*\) views for$/\1/p' help.txt)
    [ -n "$max" ] || fail "--help does not state the optimal method's view count"
    if [ "$max" -lt 8 ]; then
        cams=""
        k=0
        while [ $k -le "$max" ]; do
            cams="$cams -c cam$((k % 4)).P"
            k=$((k + 1))
        done
        # shellcheck disable=SC2086
        expect_usage_error "optimal with $((max + 1)) views" triangulate $cams pts3.txt
        grep -q "serves 2 to $max cameras" err.txt || fail "the limit is not named: $(cat err.txt)"
    fi
    # 33 cameras: more than any build's OPTRI_MAX_VIEWS (at most 32).
    set -- triangulate --method linear
    for _k in $(seq 1 11); do
        set -- "$@" -c cam0.P -c cam1.P -c cam2.P
    done
    expect_usage_error "33 cameras" "$@" pts3.txt
}

t_help_prints_the_usage_with_defaults() {
    for args in "--help" "-h" "triangulate --help"; do
        # shellcheck disable=SC2086
        run out.txt err.txt $args
        expect_rc 0 "$args"
        grep -q "Usage: optri triangulate" out.txt || fail "$args: no usage on stdout"
        grep -q -- "--f0" out.txt || fail "$args: --f0 not described"
        grep -q "default 600" out.txt || fail "$args: default f0 600 not shown"
        grep -q "optimal" out.txt && grep -q "linear" out.txt || fail "$args: methods not shown"
        grep -q "default" out.txt || fail "$args: no defaults"
        [ ! -s err.txt ] || fail "$args: wrote to stderr"
    done
    run out.txt err.txt --version
    expect_rc 0 "--version"
    grep -q "^optri [0-9]*\.[0-9]*\.[0-9]*$" out.txt || fail "--version printed $(cat out.txt)"
}

t_missing_points_file_exits_2_naming_it() {
    scene 3
    run out.csv err.txt triangulate -c cam0.P -c cam1.P no_points.txt
    expect_rc 2 "missing points file"
    grep -q "no_points.txt" err.txt || fail "stderr does not name the file: $(cat err.txt)"
    mkdir points_dir
    run out.csv err.txt triangulate -c cam0.P -c cam1.P points_dir
    expect_rc 2 "directory as points file"
    grep -q "points_dir" err.txt || fail "stderr does not name the directory: $(cat err.txt)"
}

t_write_error_exits_1() {
    [ -w /dev/full ] || fail "/dev/full is needed for this test"
    scene 3
    run out.txt err.txt triangulate -c cam0.P -c cam1.P -o /dev/full pts2.txt
    expect_rc 1 "writing to /dev/full"
    grep -q "write error" err.txt || fail "no write error reported: $(cat err.txt)"
    "$OPTRI" triangulate -c cam0.P -c cam1.P pts2.txt >/dev/full 2>err.txt
    rc=$?
    expect_rc 1 "stdout to /dev/full"
}

t_progress_stays_silent_when_stderr_is_not_a_terminal() {
    scene 12000
    size=$(wc -c <pts3.txt)
    [ "$size" -gt 1048576 ] || fail "input of $size bytes is too small to show progress"
    run o.csv err.txt triangulate -c cam0.P -c cam1.P -c cam2.P pts3.txt
    expect_rc 0 "file"
    [ ! -s err.txt ] || fail "stderr is not empty: $(head -c 200 err.txt)"
    cat pts3.txt | "$OPTRI" triangulate -c cam0.P -c cam1.P -c cam2.P >o2.csv 2>err.txt
    [ ! -s err.txt ] || fail "stderr is not empty for a pipe: $(head -c 200 err.txt)"
    [ "$(rows o.csv)" -eq 12000 ] || fail "$(rows o.csv) rows"
}

t_progress_bar_is_drawn_on_a_terminal() {
    [ -n "${SCRIPT:-}" ] || SCRIPT=script
    scene 12000
    # script(1) runs the command on a pseudo-terminal and copies it to ts.txt.
    "$SCRIPT" -q -e -c "'$OPTRI' triangulate -c cam0.P -c cam1.P -c cam2.P -o o.csv pts3.txt" \
        ts.txt </dev/null >/dev/null 2>&1 || fail "script/optri failed"
    grep -q "100%  12000 tracks" ts.txt ||
        fail "no finished progress bar on the terminal: $(head -c 300 ts.txt)"
    [ "$(rows o.csv)" -eq 12000 ] || fail "$(rows o.csv) rows under a terminal"
    "$SCRIPT" -q -e \
        -c "'$OPTRI' triangulate --no-progress -c cam0.P -c cam1.P -c cam2.P -o o.csv pts3.txt" \
        ts2.txt </dev/null >/dev/null 2>&1 || fail "script/optri --no-progress failed"
    ! grep -q "tracks" ts2.txt || fail "--no-progress still drew a bar"
    # A small input shows no bar even on a terminal.
    head -n 100 pts3.txt >small.txt
    "$SCRIPT" -q -e -c "'$OPTRI' triangulate -c cam0.P -c cam1.P -c cam2.P -o o.csv small.txt" \
        ts3.txt </dev/null >/dev/null 2>&1 || fail "script/optri small failed"
    ! grep -q "tracks" ts3.txt || fail "a small input drew a bar"
}

# ---- the Model House tracks -------------------------------------------------

# house_tracks: house3.txt (views 0,1,2) and house2.txt (views 0,1) from the
# raw corner files; nview-corners marks a missing view with -1.
house_tracks() {
    [ -r "$HOUSE/2D/house.nview-corners" ] || fail "no Model House data in $HOUSE"
    awk 'FNR == 1 { f++ }
         f <= 3 { x[f - 1, FNR - 1] = $1; y[f - 1, FNR - 1] = $2; next }
         $1 >= 0 && $2 >= 0 {
             l = x[0, $1] "," y[0, $1] "," x[1, $2] "," y[1, $2]
             print l > "house2.txt"
             if ($3 >= 0) print l "," x[2, $3] "," y[2, $3] > "house3.txt"
         }' "$HOUSE/2D/house.000.corners" "$HOUSE/2D/house.001.corners" \
        "$HOUSE/2D/house.002.corners" "$HOUSE/2D/house.nview-corners"
    [ "$(wc -l <house3.txt)" -eq 298 ] || fail "expected 298 three-view house tracks (NOTES.md)"
    [ "$(wc -l <house2.txt)" -eq 298 ] || fail "expected 298 two-view house tracks (NOTES.md)"
}

# house_run VIEWS METHOD: house${VIEWS}_${METHOD}.csv
house_run() {
    if [ "$1" -eq 3 ]; then
        set -- "$1" "$2" -c "$HOUSE/3D/house.002.P"
    else
        set -- "$1" "$2"
    fi
    _v=$1
    _m=$2
    shift 2
    run house${_v}_$_m.csv err.txt triangulate -c "$HOUSE/3D/house.000.P" \
        -c "$HOUSE/3D/house.001.P" "$@" --method $_m house$_v.txt
    expect_rc 0 "house, $_v views, $_m"
}

# ---------------------------------------------------------------------------

command -v "t_$case_name" >/dev/null 2>&1 || fail "no such case"
"t_$case_name"
note "passed"
