; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-printed-transpose-dropped.refuted.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 03-printed-transpose-dropped: line 4 as printed: ||P^pi - P_hat^pi||_1 <= eps_T with ||.||_1 the induced matrix norm (max column sum), given only that every row is within eps_T (Eq. 4.2); a 3-state counterexample: every row moves mass into the same column
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const P_00 Real) ; P_{s0,s0}
(declare-const P_01 Real) ; P_{s0,s1}
(declare-const P_02 Real) ; P_{s0,s2}
(declare-const P_10 Real) ; P_{s1,s0}
(declare-const P_11 Real) ; P_{s1,s1}
(declare-const P_12 Real) ; P_{s1,s2}
(declare-const P_20 Real) ; P_{s2,s0}
(declare-const P_21 Real) ; P_{s2,s1}
(declare-const P_22 Real) ; P_{s2,s2}
(declare-const Ph_00 Real) ; P_hat_{s0,s0}
(declare-const Ph_01 Real) ; P_hat_{s0,s1}
(declare-const Ph_02 Real) ; P_hat_{s0,s2}
(declare-const Ph_10 Real) ; P_hat_{s1,s0}
(declare-const Ph_11 Real) ; P_hat_{s1,s1}
(declare-const Ph_12 Real) ; P_hat_{s1,s2}
(declare-const Ph_20 Real) ; P_hat_{s2,s0}
(declare-const Ph_21 Real) ; P_hat_{s2,s1}
(declare-const Ph_22 Real) ; P_hat_{s2,s2}
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(assert (and (>= P_00 0.0)
     (>= P_01 0.0)
     (>= P_02 0.0)
     (>= P_10 0.0)
     (>= P_11 0.0)
     (>= P_12 0.0)
     (>= P_20 0.0)
     (>= P_21 0.0)
     (>= P_22 0.0)
     (>= Ph_00 0.0)
     (>= Ph_01 0.0)
     (>= Ph_02 0.0)
     (>= Ph_10 0.0)
     (>= Ph_11 0.0)
     (>= Ph_12 0.0)
     (>= Ph_20 0.0)
     (>= Ph_21 0.0)
     (>= Ph_22 0.0)
     (= (+ 0.0 P_00 P_01 P_02) 1.0)
     (= (+ 0.0 P_10 P_11 P_12) 1.0)
     (= (+ 0.0 P_20 P_21 P_22) 1.0)
     (= (+ 0.0 Ph_00 Ph_01 Ph_02) 1.0)
     (= (+ 0.0 Ph_10 Ph_11 Ph_12) 1.0)
     (= (+ 0.0 Ph_20 Ph_21 Ph_22) 1.0))) ; [domain] two 3-state stochastic matrices
(assert (let ((a!1 (+ 0.0
              (ite (>= (- P_00 Ph_00) 0.0) (- P_00 Ph_00) (- (- P_00 Ph_00)))
              (ite (>= (- P_01 Ph_01) 0.0) (- P_01 Ph_01) (- (- P_01 Ph_01)))
              (ite (>= (- P_02 Ph_02) 0.0) (- P_02 Ph_02) (- (- P_02 Ph_02)))))
      (a!2 (+ 0.0
              (ite (>= (- P_10 Ph_10) 0.0) (- P_10 Ph_10) (- (- P_10 Ph_10)))
              (ite (>= (- P_11 Ph_11) 0.0) (- P_11 Ph_11) (- (- P_11 Ph_11)))
              (ite (>= (- P_12 Ph_12) 0.0) (- P_12 Ph_12) (- (- P_12 Ph_12)))))
      (a!3 (+ 0.0
              (ite (>= (- P_20 Ph_20) 0.0) (- P_20 Ph_20) (- (- P_20 Ph_20)))
              (ite (>= (- P_21 Ph_21) 0.0) (- P_21 Ph_21) (- (- P_21 Ph_21)))
              (ite (>= (- P_22 Ph_22) 0.0) (- P_22 Ph_22) (- (- P_22 Ph_22))))))
  (and (<= a!1 eps_T) (<= a!2 eps_T) (<= a!3 eps_T)))) ; [premise: Eq. 4.2] each row within eps_T
(define-fun goal () Bool (let ((a!1 (+ 0.0
              (ite (>= (- P_00 Ph_00) 0.0) (- P_00 Ph_00) (- (- P_00 Ph_00)))
              (ite (>= (- P_10 Ph_10) 0.0) (- P_10 Ph_10) (- (- P_10 Ph_10)))
              (ite (>= (- P_20 Ph_20) 0.0) (- P_20 Ph_20) (- (- P_20 Ph_20))))))
  (<= a!1 eps_T)))
(assert (not goal))
(check-sat)
(get-model)
