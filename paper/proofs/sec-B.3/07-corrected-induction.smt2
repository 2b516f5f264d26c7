; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-corrected-induction.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 07-corrected-induction: the corrected step: ||M^t||_1 >= max(0, b)^t
; lemmas: power_range, induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (>= M bt)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const M Real) ; ||M^t_s||_1, the t-step overlap mass
(declare-const Mn Real) ; ||M^{t+1}_s||_1
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const b Real) ; gamma - (|S| - 1) eps_T
(declare-const bn Real) ; b^(t+1)
(declare-const bp Real) ; max(0, gamma - (|S| - 1) eps_T)
(declare-const bt Real) ; b^t
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(declare-const o_min Real) ; min_s ||P_bar_s||_1
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 1)) ; [domain] |S| >= 1
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= b a!1))) ; [definition: b]
(assert (>= Mn (* M o_min))) ; [proof: eq-4.10/07-chain-to-min] lines 1-7 of the chain before Eq. 4.10, which use only non-negative entries
(assert (>= o_min b)) ; [premise: step 05 at the minimising state]
(assert (and (>= M 0.0) (>= Mn 0.0) (>= o_min 0.0))) ; [domain] masses are non-negative
(assert (= bp (ite (>= b 0.0) b 0.0))) ; [definition: max(0, b)]
(assert (and (>= M bt) (>= bt 0.0))) ; [premise: induction hypothesis] bt = max(0, b)^t
(assert (= bn (* bp bt))) ; [lemma: power_range] bn = max(0, b)^(t+1)
(define-fun goal () Bool (>= Mn bn))
(assert (not goal))
(check-sat)
