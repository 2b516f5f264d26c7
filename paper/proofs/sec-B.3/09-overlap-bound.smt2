; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 09-overlap-bound.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 09-overlap-bound: termwise: ||M^t_s||_1 >= max(0, b)^t and eps_R - R_MAX <= 0
; lemmas: series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= S2 S3)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const M Real) ; ||M^t_s||_1, the t-step overlap mass
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const bt Real) ; b^t
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(declare-const w Real) ; gamma^t
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 1)) ; [domain] |S| >= 1
(assert (>= M bt)) ; [step: 07-corrected-induction]
(define-fun goal () Bool (<= (+ (* R_MAX w) (* (- eps_R R_MAX) M))
    (+ (* R_MAX w) (* (- eps_R R_MAX) bt))))
(assert (not goal))
(check-sat)
