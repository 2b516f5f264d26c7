; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 10-geometric-sums.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 10-geometric-sums: sum_t gamma^t = 1/(1-gamma), sum_t max(0, b)^t = 1/(1 - max(0, b)) (0 <= max(0, b) <= gamma < 1)
; lemmas: geometric_series, series_linear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the sharp form
(declare-const G1 Real) ; sum_t gamma^t
(declare-const G2 Real) ; sum_t max(0, b)^t
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const S3 Real) ; the series on line 3 of the mirrored chain
(declare-const b Real) ; gamma - (|S| - 1) eps_T
(declare-const bp Real) ; max(0, gamma - (|S| - 1) eps_T)
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 1)) ; [domain] |S| >= 1
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= b a!1))) ; [definition: b]
(assert (= bp (ite (>= b 0.0) b 0.0))) ; [definition: max(0, b)]
(assert (=> (and (>= gamma 0.0) (< gamma 1.0)) (= (* G1 (- 1.0 gamma)) 1.0))) ; [lemma: geometric_series]
(assert (=> (and (>= bp 0.0) (< bp 1.0)) (= (* G2 (- 1.0 bp)) 1.0))) ; [lemma: geometric_series]
(assert (= S3 (+ (* R_MAX G1) (* (- eps_R R_MAX) G2)))) ; [lemma: series_linear] the sum of line 3
(assert (= B (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp))))) ; [definition: the sharp form]
(define-fun goal () Bool (= S3 B))
(assert (not goal))
(check-sat)
